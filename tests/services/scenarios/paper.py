"""The paper preset: the services on config/paper/*.yaml, as
scripts/run.sh --paper starts them, publish rt/obstacles/disc_map, and the
grid viewer writes it as disc_map.png."""
import os
import tempfile

# The preset's files, from this folder (tests/services).
PAPER_CONFIG = os.path.join("..", "..", "config", "paper")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
FILES = {"tilt": "tilt.yaml", "obstacles": "obstacle.yaml", "camera": "camera.yaml"}


def scenario_paper(run):
    """Grids, and the disc map written by the viewer beside them."""
    for name in ("tilt", "obstacles", "camera"):
        run.start(name, os.path.join(PAPER_CONFIG, FILES[name]))
    with tempfile.TemporaryDirectory() as snapshots:
        viewer = run.spawn("viewer", [
            run.bin("clients/grid_viewer/xhmap-grid-viewer"), "--domain", str(run.domain),
            "--plain", "--frames", "20", "--timeout", "20", "--snapshots", snapshots,
            "--snapshot-period", "0.5"])
        status = viewer.wait(40)
        run.check(status == 0, "the viewer received 20 grids (exit %s)" % status)
        path = os.path.join(snapshots, "disc_map.png")
        header = b""
        if os.path.exists(path):
            with open(path, "rb") as f:
                header = f.read(len(PNG_SIGNATURE))
        run.check(header == PNG_SIGNATURE,
                  "it wrote disc_map.png from rt/obstacles/disc_map beside grid.png: %s"
                  % sorted(os.listdir(snapshots)))
