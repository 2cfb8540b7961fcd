#!/usr/bin/env python3
"""Runs one kind of bad input of tests/apps/bad_inputs.txt through the real reachcast binary.

Usage: bad_input_test.py CLI SOURCE_DIR DATA_DIR KIND

The kind passes if the command exits with the table's code (2 or 3), is not killed by a signal
and does not hang, prints one line on stderr (at most three when a hint follows) that mentions
the table's text and echoes no more than a bounded excerpt of the input, leaves an existing
output file untouched and leaves no temporary file behind.
"""

import os
import shlex
import shutil
import stat
import subprocess
import sys
import tempfile

TIMEOUT = 60  # seconds; every refusal here is immediate, so this only catches hangs
MAX_STDERR = 600  # characters: paths plus an excerpt of at most about 60 of the input
SENTINEL = "existing output, must stay untouched\n"


def read_table(path):
    rows = {}
    with open(path, encoding="utf-8") as table:
        for line in table:
            if not line.strip() or line.startswith("#"):
                continue
            kind, code, mentions, command = (part.strip() for part in line.split("|", 3))
            rows[kind] = (int(code), mentions, command)
    return rows


class Files:
    """Writes the bad input files of the table into a work folder, from real recordings."""

    def __init__(self, work, source, data):
        self.work = work
        self.source = source
        self.training = os.path.join(data, "tro2016", "training")
        self.rec = os.path.join(self.training, "human_one", "[0593-0731]_human1_.csv")
        self.partner = os.path.join(self.training, "human_two", "[0593-0731]_human2_.csv")
        self.scene = os.path.join(data, "tro2016", "scene.json")

    def path(self, name):
        return os.path.join(self.work, name)

    def write(self, name, text, mode="w"):
        with open(self.path(name), mode) as out:
            out.write(text)
        return self.path(name)

    def rows(self):
        with open(self.rec) as f:
            return [line.rstrip("\n").split(",") for line in f if line.strip()]

    def recording(self, name, edit):
        rows = self.rows()
        edit(rows)
        return self.write(name, "".join(",".join(r) + "\n" for r in rows))

    def set_field(self, name, row, column, value):
        def edit(rows):
            rows[row][column] = value
        return self.recording(name, edit)

    def sparse(self, name, size):
        with open(self.path(name), "wb") as f:
            f.truncate(size)
        return self.path(name)

    def make(self, what):
        p = self.path
        if what == "columns":
            return self.recording("columns.csv", lambda rows: rows[1].__delitem__(slice(4, None)))
        if what == "truncated":
            text = "".join(",".join(r) + "\n" for r in self.rows())
            return self.write("truncated.csv", text[: text.rfind(",", 0, len(text) - 200)])
        if what == "text":
            return self.set_field("text.csv", 3, 7, "abc")
        if what == "nan":
            return self.set_field("nan.csv", 3, 7, "nan")
        if what == "inf":
            return self.set_field("inf.csv", 3, 7, "-inf")
        if what == "overflow":
            return self.set_field("overflow.csv", 3, 7, "1e400")
        if what == "long_field":
            return self.set_field("long_field.csv", 3, 7, "1" * 20000)
        if what == "huge_field":
            return self.set_field("huge_field.csv", 3, 7, "1" * 10_000_000)
        if what == "dt_negative":
            return self.set_field("dt_negative.csv", 5, 0, "-0.01")
        if what == "dt_zero":
            return self.set_field("dt_zero.csv", 5, 0, "0")
        if what == "dt_huge":
            return self.set_field("dt_huge.csv", 1, 0, "1e308")
        if what == "dt_tiny":
            return self.set_field("dt_tiny.csv", 1, 0, "5e-324")
        if what == "dt_above_1":
            return self.set_field("dt_above_1.csv", 1, 0, "2.5")
        if what == "pelvis_huge":
            return self.set_field("pelvis_huge.csv", 2, 1, "1e308")
        if what == "pelvis_far":
            return self.set_field("pelvis_far.csv", 2, 2, "150")
        if what == "angle_far":
            return self.set_field("angle_far.csv", 2, 21, "-200")
        if what == "unused_column_far":
            return self.set_field("unused_column_far.csv", 2, 40, "1e300")
        if what == "one_frame":
            return self.recording("one_frame.csv", lambda rows: rows.__delitem__(slice(1, None)))
        if what == "empty":
            return self.write("empty.csv", "")
        if what == "blank":
            return self.write("blank.csv", " \n\t\r\n\n")
        if what == "binary":
            return self.write("binary.csv", bytes(range(256)) * 40, "wb")
        if what == "header":
            names = ",".join("c%d" % i for i in range(50))
            return self.recording("header.csv", lambda rows: rows.insert(0, [names]))
        if what == "too_large":
            return self.sparse("too_large.csv", 100 << 20)
        if what == "short_partner":
            with open(self.partner) as f:
                lines = f.readlines()
            return self.write("short_partner.csv", "".join(lines[:-5]))
        if what == "short_pair":
            for folder in ("one", "two"):
                os.makedirs(p("pair_" + folder), exist_ok=True)
            shutil.copy(self.rec, p("pair_one"))
            with open(self.partner) as f:
                lines = f.readlines()
            name = os.path.basename(self.partner)
            self.write(os.path.join("pair_two", name), "".join(lines[:-1]))
            return p("pair_one") + " --partners " + p("pair_two")
        if what in ("dev_full", "dev_null"):
            # A link to the device, never the device itself: a reader that wrongly renames over
            # the output replaces the link, not the machine's device.
            os.symlink("/dev/" + what[4:], p(what))
            return p(what)
        if what == "fifo":
            os.mkfifo(p("fifo"))
            return p("fifo")
        if what == "file_as_folder":
            self.write("plain_file", "a file\n")
            return p(os.path.join("plain_file", "out.csv"))
        # JSON files
        if what == "scene_deep":
            return self.write("deep.json", '{"obstacles": ' + "[" * 100000 + "]" * 100000 + "}")
        if what == "scene_overflow":
            return self.write("overflow.json", '{"obstacles": [{"name": "a", "shape": "sphere", '
                              '"radius": 0.1, "xyz": [1e400, 0, 0]}]}')
        if what == "scene_many":
            one = '{"name": "b%d", "shape": "sphere", "radius": 0.01, "xyz": [5, 5, 5]}'
            items = ",".join(one % i for i in range(200000))
            return self.write("many.json", '{"obstacles": [' + items + "]}")
        if what == "scene_syntax":
            return self.write("syntax.json", '{"obstacles": [{"name": "a",,}]}')
        if what == "scene_array":
            return self.write("array.json", '[{"name": "a"}]')
        if what == "scene_shape":
            return self.write("shape.json", '{"obstacles": [{"name": "a", "shape": "cone", '
                              '"xyz": [0, 0, 0]}]}')
        if what == "scene_negative":
            return self.write("negative.json", '{"obstacles": [{"name": "a", "shape": "box", '
                              '"size": [0.1, -0.2, 0.1], "xyz": [0, 0, 0]}]}')
        if what == "scene_far":
            return self.write("far.json", '{"obstacles": [{"name": "a", "shape": "sphere", '
                              '"radius": 0.1, "xyz": [1000, 0, 0]}]}')
        if what == "scene_duplicate":
            one = '{"name": "a", "shape": "sphere", "radius": 0.1, "xyz": [0, 0, 0]}'
            return self.write("duplicate.json", '{"obstacles": [' + one + ", " + one + "]}")
        if what == "scene_huge_name":
            one = '{"name": "' + "n" * 5_000_000 + '", "shape": "sphere", "radius": 1, "xyz": [0, 0, 0]}'
            return self.write("huge_name.json", '{"obstacles": [' + one + ", " + one + "]}")
        if what == "scene_huge_number":
            return self.write("huge_number.json", '{"obstacles": [{"name": "a", "shape": '
                              '"sphere", "radius": -0.' + "1" * 10_000_000 + ', "xyz": [0, 0, 0]}]}')
        if what == "scene_utf8":
            return self.write("utf8.json", b'{"obstacles": [{"name": "\xff\xfe", "shape": "box"}]}',
                              "wb")
        if what == "scene_too_large":
            return self.sparse("too_large.json", 20 << 20)
        if what == "weights_syntax":
            return self.write("weights_syntax.json", '{"weights": {"smoothness/config_jerk": }}')
        if what == "weights_overflow":
            return self.write("weights_overflow.json",
                              '{"weights": {"smoothness/config_jerk": -1e400}}')
        if what == "weights_deep":
            return self.write("weights_deep.json", '{"weights": ' + "{\"a\": " * 100000 + "1" +
                              "}" * 100000 + "}")
        if what == "weights_text":
            return self.write("weights_text.json", '{"weights": {"smoothness/config_jerk": "x"}}')
        if what == "weights_unknown":
            return self.write("weights_unknown.json", '{"weights": {"smoothness/jerkiness": 1}}')
        if what == "weights_missing":
            return self.write("weights_missing.json", '{"normalization": {"mode": "none"}}')
        if what == "limits_order":
            return self.limits("limits_order.json", "rElbowZ", '{"lower": 1.0, "upper": -1.0}')
        if what == "limits_far":
            return self.limits("limits_far.json", "PelvisTransX", '{"lower": -1e308, "upper": 1}')
        if what == "limits_overflow":
            return self.limits("limits_overflow.json", "PelvisTransX", '{"lower": 1e999, "upper": 1}')
        if what.startswith("robot_"):
            return self.robot(what)
        if what == "limits_missing":
            return self.limits("limits_missing.json", "rWristY", None)
        raise KeyError("no input named " + what)

    def robot(self, what):
        if what == "robot_map_bad_link":
            return self.write("map.json", '{"pelvis": {"link": "torso_lift_link"}, '
                              '"shoulder": {"link": "r_shoulder_lift_link"}, '
                              '"elbow": {"link": "r_elbow_flex_link"}, "wrist": {"link": "no_such_link"}}')
        if what == "robot_bare_urdf":
            return self.write("bare.urdf", '<robot name="bare"><link name="a"/><link name="b"/>'
                              '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
                              '<axis xyz="0 0 1"/></joint></robot>')
        if what == "robot_dae_urdf":
            return self.write("dae.urdf", '<robot name="dae"><link name="a"><collision><geometry>'
                              '<mesh filename="body.dae"/></geometry></collision></link></robot>')
        if what == "robot_bad_trajectory":
            return self.write("robot.csv", "time,torso_lift_joint,elbow\n0,0.1,0.2\n")
        if what == "robot_far_scenario":
            with open(os.path.join(self.source, "models", "pr2_like_tro2016_scenario.json")) as f:
                text = f.read()
            import json
            doc = json.loads(text)
            doc["points"].insert(1, [5, 5, 1])
            return self.write("far_scenario.json", json.dumps(doc))
        raise KeyError("no input named " + what)

    def limits(self, name, dof, replacement):
        import json
        with open(os.path.join(self.source, "models", "tro2016_limits.json")) as f:
            doc = json.load(f)
        if replacement is None:
            del doc[dof]
            text = json.dumps(doc)
        else:
            doc[dof] = "@"
            text = json.dumps(doc).replace('"@"', replacement)
        return self.write(name, text)


def main():
    cli, source, data, kind = sys.argv[1:5]
    data = os.environ.get("REACHCAST_DATA", data)
    if not os.path.isdir(data):  # the bad inputs are made from the shared recordings
        print("shared data not found at %s (set REACHCAST_DATA)" % data)
        if os.environ.get("CI") == "true":
            print("CI=true: missing data is a failure")
            return 1
        return 77
    table = read_table(os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_inputs.txt"))
    code, mentions, command = table[kind]
    assert code in (2, 3), "the table's exit code must be 2 or 3"
    work = tempfile.mkdtemp(prefix="reachcast_bad_input_")
    try:
        files = Files(work, source, data)
        out = files.write("out.csv", SENTINEL)
        values = {"rec": files.rec, "partner": files.partner, "scene": files.scene,
                  "training": files.training, "embedded": os.path.join(source, "data", "tro2016"),
                  "models": os.path.join(source, "models"),
                  "W": work, "out": out}
        text = command
        while "{make:" in text:
            start = text.index("{make:")
            end = text.index("}", start)
            text = text[:start] + files.make(text[start + 6:end]) + text[end + 1:]
        text = text.format(**values)
        before = sorted(os.listdir(work))
        try:
            run = subprocess.run([cli] + shlex.split(text), capture_output=True, timeout=TIMEOUT,
                                 stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            print("FAIL %s: no answer within %d s: reachcast %s" % (kind, TIMEOUT, text))
            return 1
        err = run.stderr.decode("utf-8", "replace")
        problems = []
        if run.returncode < 0:
            problems.append("killed by signal %d" % -run.returncode)
        elif run.returncode != code:
            problems.append("exit code %d, expected %d" % (run.returncode, code))
        lines = err.splitlines()
        if not (len(lines) == 1 or (1 < len(lines) <= 3 and "hint" in lines[1].lower())):
            problems.append("%d lines on stderr, expected one" % len(lines))
        if lines and not lines[0].startswith("reachcast: "):
            problems.append("stderr does not start with 'reachcast: '")
        if mentions not in err:
            problems.append("stderr does not mention '%s'" % mentions)
        if len(err) > MAX_STDERR:
            problems.append("stderr of %d characters, expected at most %d" % (len(err), MAX_STDERR))
        if "internal error" in err:
            problems.append("an internal error")
        with open(out) as f:
            if f.read() != SENTINEL:
                problems.append("the existing output file was changed")
        after = sorted(os.listdir(work))
        if after != before:
            problems.append("files appeared or vanished in the work folder: %s" %
                            sorted(set(after) ^ set(before)))
        if "fifo" in text and not stat.S_ISFIFO(os.stat(files.path("fifo")).st_mode):
            problems.append("the pipe was replaced")
        for device in ("dev_full", "dev_null"):
            link = files.path(device)
            if os.path.lexists(link) and not (os.path.islink(link) and
                                              stat.S_ISCHR(os.stat(link).st_mode)):
                problems.append("the link to /dev/%s was replaced" % device[4:])
        print("reachcast %s\n-> exit %d, stderr: %s" % (text[:300], run.returncode, err[:MAX_STDERR]))
        for p in problems:
            print("FAIL %s: %s" % (kind, p))
        return 1 if problems else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
