"""The robot node's agreement with the world: the settings every node of a run shares.

Mixed into ``PredatorNode`` (as ``PredatorFaults`` is). The world's latched
``run_config`` decides: a value this robot was given must equal the world's (else it
refuses in one line, before it announces its action topic), a value left unset is
taken from the world; and a policy trained in another setting is named once.
"""

from __future__ import annotations

from dataclasses import asdict, replace

from std_msgs.msg import String

from pursuit_sim.ros_interface import settle_with_world
from pursuit_sim.ros_parameters import ParameterError, with_values
from pursuit_sim.summary import POLICY_DIGEST

from .params import PredatorParams
from .ros_motion_parameters import motion_policy

# run_config's top level (RunConfig.published): what a robot takes or checks
RUN_KEYS = ("motion", "policy_file", "learn_online", POLICY_DIGEST)


class RobotAgreement:
    """``_on_run_config`` and what it reads (the node's parameters, brain and policy)."""

    def _shared_values(self) -> dict:
        """Every value the run's configuration may hold for a robot: the world's (always
        published), and the robot's algorithm (``PredatorParams``) and motion (only in
        the launcher's whole run configuration, ``run_pursuit.sh`` or ``-p run_config``)."""
        w = self.weights
        return {**asdict(self.params), "motion": self.motion, "learn_online": self.learn_online,
                "n_predators": self.expected_predators, "topology": self.topology,
                "l1": w.l1, "l2": w.l2, "l3": w.l3, "l4": w.l4}

    def _on_run_config(self, message: String) -> None:
        """The world's configuration (latched): a value of ``_shared_values`` this robot
        was given must equal the world's, else the robot refuses in one line before it announces
        its action topic; a value left unset is taken from the world. The brain is
        rebuilt if the map came first and a value it was built with changed."""
        # Once the robot has sensed (a late run_config) nothing can be taken any more.
        settled = settle_with_world(self, message.data, self._shared_values(),
                                    frozen=self.sensed_tick is not None,
                                    check=self._check_values, sections=("predator",),
                                    top=RUN_KEYS)
        if settled is None:
            return
        world, values, adopted, (params, policy_file, policy) = settled
        if policy is not self.policy:
            if policy_file != self.policy_file:
                self.get_logger().info(f"the world's policy_file {policy_file} (left unset "
                                       "here)")
            self.motion, self.policy_file, self.policy = values["motion"], policy_file, policy
            adopted = [*adopted, "policy_file"]  # the brain's motion changes
        self._warn_if_trained_elsewhere(world)
        if not adopted:
            self._announce_if_ready()
            self._take_early_state()
            return
        self.expected_predators, self.topology = values["n_predators"], values["topology"]
        self.learn_online = values["learn_online"]
        self.params = params
        self.weights = replace(self.weights, **{k: values[k] for k in ("l1", "l2", "l3", "l4")})
        if self.brain is not None and set(adopted) - {"n_predators"}:
            self.brain = self._build_brain(self._blocked)
        if "n_predators" in adopted and self._direct_sub is not None:
            # its depth is per writer (fan_in_qos), made for the default team size
            self.destroy_subscription(self._direct_sub)
            self._direct_sub = None
            self._direct_sightings(True)
        self._announce_if_ready()
        self._take_early_state()

    def _take_early_state(self) -> None:
        """A state that came before the agreement (a restart mid-run) waited for it."""
        state, self.early_state = self.early_state, None
        if state is not None:
            self._on_state(state)

    def _check_values(self, values: dict, run: dict) -> tuple[PredatorParams, str, object]:
        """The agreed values, checked before any is taken (a ParameterError refuses):
        the id within the world's robots, the algorithm's parameters valid together, the
        policy loadable and the run's (``policy_sha256``). Returns those parameters, the
        policy file and the policy.

        The policy file is the robot's own path when it was given one (the run's file may
        lie elsewhere on another host), else the run's; either way its bytes must be the
        run's, when the run names them."""
        if self.predator_id >= values["n_predators"]:
            raise ParameterError(f"parameter id must be < n_predators "
                                 f"({values['n_predators']}, the world's), got "
                                 f"{self.predator_id}")
        params = with_values(self.params, values)
        own_path = "policy_file" in self._given or self.sensed_tick is not None
        policy_file = self.policy_file if own_path else run.get("policy_file", "")
        if not isinstance(policy_file, str):
            raise ParameterError(f"the world's policy_file must be a path, got {policy_file!r}")
        same = (values["motion"], policy_file) == (self.motion, self.policy_file)
        policy = self.policy if same else motion_policy(values["motion"], policy_file)
        wanted = run.get(POLICY_DIGEST)
        mine = policy.file_sha256 if policy is not None else None
        if wanted and mine != wanted:
            where = f"policy file {policy_file}" if policy_file else "the committed policy"
            raise ParameterError(
                f"parameter policy_file: {where} here (sha256 {(mine or 'none')[:16]}) is "
                f"not the run's policy (sha256 {wanted[:16]}): give this robot a copy of "
                f"the run's file with -p policy_file:=PATH")
        return params, policy_file, policy

    def _warn_if_trained_elsewhere(self, world: dict) -> None:
        """The headless runner's warning (``headless.setting_warning``), once: where the
        world's setting differs from the one the policy was trained in (the map and the
        teams; a hand-started world's run_config holds no team strategy to compare)."""
        if self.policy is None:
            return
        trained_strategy = self.policy.training.get("strategy")
        self.trained_elsewhere = self.policy.setting_differences(world, trained_strategy)
        if self.trained_elsewhere:
            items = "; ".join(f"{name} {trained}, here {now}"
                              for name, trained, now in self.trained_elsewhere)
            self.get_logger().warning(f"the {self.motion} policy was trained in another "
                                      f"setting ({items}); using it anyway")
