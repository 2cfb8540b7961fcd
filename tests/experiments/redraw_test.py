#!/usr/bin/env python3
"""The report's plots/redraw.py redraws every figure of a small experiment from its CSV files.

Usage: redraw_test.py REACHCAST_BIN SOURCE_DIR. Exit 77 (skipped) without matplotlib, unless
CI=true, where it is a failure.
"""
import os
import pathlib
import subprocess
import sys
import tempfile


def main():
    binary, source = sys.argv[1], pathlib.Path(sys.argv[2])
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("matplotlib is missing (scripts/install-deps.sh installs python3-matplotlib)")
        return 1 if os.environ.get("CI") == "true" else 77
    data = source / "data" / "tro2016"
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        # Three training pairs and two test motions of the embedded subset.
        ones = sorted((data / "human_one").glob("*.csv"))[:5]
        for i, one in enumerate(ones):
            folder = work / ("train" if i < 3 else "test")
            for person in ("human_one", "human_two"):
                (folder / person).mkdir(parents=True, exist_ok=True)
                two = data / "human_two" / one.name.replace("human1", "human2")
                src = one if person == "human_one" else two
                if src.exists():
                    (folder / person / src.name).symlink_to(src)
        out = work / "out"
        subprocess.run([binary, "experiment", "generalization", "--train", work / "train",
                        "--test", work / "test", "--scene", data / "scene.json",
                        "--methods", "ioc,min-jerk,gmm-gmr-10", "--runs", "1", "--samples", "4",
                        "--iterations", "6", "--replan-iterations", "2", "--threads", "2",
                        "-o", out], check=True, capture_output=True)
        plots = out / "plots"
        csvs = sorted(plots.glob("*.csv"))
        names = {p.stem for p in csvs}
        expected = {"dtw_task", "dtw_joints", "palm-error", "ioc-vs-min-jerk", "weights"}
        assert expected <= names, f"missing figure data: {expected - names}"
        assert {p.stem for p in plots.glob("*.svg")} == names, "every figure has its CSV"
        # The script redraws from its own folder by default, into PNG files next to the CSVs.
        result = subprocess.run([sys.executable, plots / "redraw.py"], capture_output=True,
                                text=True, cwd=work)
        assert result.returncode == 0, result.stderr
        for csv in csvs:
            png = csv.with_suffix(".png")
            assert png.is_file(), f"{png.name} not written"
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{png.name} is not a PNG"
            assert png.stat().st_size > 2000, f"{png.name} looks empty"
        # A folder without figure data is refused with one line naming it.
        empty = work / "empty"
        empty.mkdir()
        result = subprocess.run([sys.executable, plots / "redraw.py", empty], capture_output=True,
                                text=True)
        assert result.returncode == 2 and "no .csv file" in result.stderr, result.stderr
        print(f"redrew {len(csvs)} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
