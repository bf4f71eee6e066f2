"""The three xhmap services and xhmap_service_probe of one build folder,
started as separate processes on one domain with DDS kept on this machine
(ROS_LOCALHOST_ONLY=1 and the localhost profile)."""
import os

from . import probe, scene
from .process import Process

# Service name -> (program in the build folder, its default configuration file).
PROGRAMS = {
    "camera": ("services/camera/xhmap-camera", "camera.yaml"),
    "tilt": ("services/tilt/xhmap-tilt", "tilt.yaml"),
    "obstacles": ("services/obstacle/xhmap-obstacles", "obstacle.yaml"),
}
PROBE = "tests/services/xhmap_service_probe"


# The ROS 2 variables that choose the domain and the discovery.
ROS_VARIABLES = ("ROS_DOMAIN_ID", "ROS_LOCALHOST_ONLY", "ROS_AUTOMATIC_DISCOVERY_RANGE",
                 "ROS_STATIC_PEERS", "ROS_DISCOVERY_SERVER")


def clean_dds_env(profiles_file, **ros):
    """This process's environment without any ROS_VARIABLES but those given
    in 'ros', with the Fast DDS profiles 'profiles_file'."""
    env = {k: v for k, v in os.environ.items() if k not in ROS_VARIABLES}
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles_file
    env.update(ros)
    return env


def dds_env(profiles_file, cyclone_config=None, base=None):
    """The environment of a DDS process: 'base' (default: this process's)
    with the Fast DDS profiles, localhost only, and a Cyclone DDS
    configuration when given."""
    env = dict(os.environ if base is None else base)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profiles_file
    env["ROS_LOCALHOST_ONLY"] = "1"
    env["CYCLONEDDS_URI"] = cyclone_config or ""
    return env


class Services:
    """Starts services and probes; keeps every process it started in
    'procs' (in start order) until stop_all()."""

    def __init__(self, build_dir, config_dir, domain, env, process_class=Process):
        self.build_dir = build_dir
        self.config_dir = config_dir
        self.domain = domain
        self.env = env
        self.process_class = process_class
        self.procs = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop_all()
        return False

    def bin(self, relative):
        """A program of the build folder."""
        return os.path.join(self.build_dir, relative)

    def spawn(self, name, argv, env=None):
        """Starts any process on this set's environment (or on 'env')."""
        p = self.process_class(argv, env=self.env if env is None else env, name=name)
        self.procs.append(p)
        return p

    def start(self, name, config=None):
        """Starts service 'name' with a configuration file of the configuration
        folder (default: the service's own; an absolute path is taken as is)."""
        program, default_config = PROGRAMS[name]
        config = os.path.join(self.config_dir, config or default_config)
        return self.spawn(name, [self.bin(program), "--config", config,
                                 "--domain", str(self.domain)])

    def probe(self, duration_s, extra=(), discs=None, points=None):
        """Starts xhmap_service_probe for 'duration_s', checking the grids
        against the scene's obstacles and free floor (by default)."""
        argv = [self.bin(PROBE), "--domain", str(self.domain), "--duration", str(duration_s)]
        argv += probe.expectation_args(scene.discs() if discs is None else discs,
                                       scene.FREE_POINTS if points is None else points)
        return self.spawn("probe", argv + list(extra))

    def stop_all(self):
        """Stops every process, the last started first."""
        for p in reversed(self.procs):
            p.stop()
