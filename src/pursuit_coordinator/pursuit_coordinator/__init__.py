"""ROS-free core of the pursuit coordinator: team formation by association rules.

Nothing here imports rclpy; the ROS node and the headless runner drive
`Coordinator`. See shared/spec/algorithm.md section 3 for what is the paper's and
what is our reading.
"""

from .attributes import EvaderInfo, PairFeatures, PredatorAttributes, Team
from .coordinator import Coordinator
from .formation import TeamBook, TeamEvent, make_team_former
from .history import History, HistoryFileError, LoadResult
from .params import CoordinatorParams

__all__ = [
    "Coordinator",
    "CoordinatorParams",
    "EvaderInfo",
    "History",
    "HistoryFileError",
    "LoadResult",
    "PairFeatures",
    "PredatorAttributes",
    "Team",
    "TeamBook",
    "TeamEvent",
    "make_team_former",
]
