from glob import glob

from setuptools import find_packages, setup

package_name = "pursuit_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        # Fast DDS profiles, and the example parameters file of a hand-started graph
        ("share/" + package_name + "/config", glob("config/*.xml") + glob("config/*.yaml")),
        ("share/" + package_name + "/rviz", glob("rviz/*.rviz")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Pursuit stack maintainers",
    maintainer_email="maintainers@users.noreply.github.com",
    description="Running pursuits: run options, headless runner, recorder, launcher, figures.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "headless = pursuit_bringup.headless:main",
            "recorder_node = pursuit_bringup.recorder_node:main",
            "run_pursuit = pursuit_bringup.script_entry:run_pursuit",
        ],
    },
)
