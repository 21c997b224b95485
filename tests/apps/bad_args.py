#!/usr/bin/env python3
"""Every command's flags and arguments tried with generated bad values.

For each subcommand, a base invocation that works (on fixtures made here with the program
itself) has one flag or argument at a time replaced by NaN, infinities, a huge number, a negative
one, an empty string, bytes that are not UTF-8, and (for files it writes) a path that cannot be
written. The flags are read from each subcommand's --help, so a new flag is tried without
changing this file. What must hold (issue 16): no run ends by a signal or with a status other
than 0, 1, 2; a failing run says why on stderr; a run given NaN, an infinity, an empty string or
non-UTF-8 bytes does not hang.

    bad_args.py LIGHTPAINT DATA_DIR WORK_DIR [--jobs N] [--only SUBCOMMAND]
"""
import concurrent.futures
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

NONSENSE = ["nan", "inf", "", b"\xff\xfe.x"]  # must be refused (or harmless), never hang
OTHER = ["-1", "1e300"]
HUGE_INT = "99999999999999999999"  # beyond 64 bits: for integer flags
UNWRITABLE = ["/proc/lightpaint-no/such.out", "{work}"]  # a folder where a file is expected
TIMEOUT_S = 20

# Flags that write a file or folder (their bad values include unwritable paths).
OUTPUTS = {"--out", "--image", "--svg", "--log", "--linear", "--compare", "--programs"}
# Flags whose value is a shell command, a host name or free text: a bad value is a failing
# command or address, still to be reported with a status and a message.
FREE_TEXT = {"--on-lit-start", "--on-lit-end"}


def base_commands(f):
    """A working invocation per subcommand, quick to run. f: the fixtures' paths."""
    ports = "--rtde-port 1 --script-port 1 --dashboard-port 1"
    return {
        "info": ["info", f["model"]],
        "slice": ["slice", f["model"], "--normal", "0,0,1", "--offset", "0", "--svg", f["w"] + "/s.svg"],
        "slice-bench": ["slice-bench", f["model"], "--planes", "5", "--repeat", "1"],
        "plan": ["plan", f["model"], "--exposure", "2", "--out", f["w"] + "/p.json"],
        "calibrate pattern": ["calibrate", "pattern", "--out", f["w"] + "/board.png"],
        "calibrate camera": ["calibrate", "camera", *f["images"][:6], "--out", f["w"] + "/cam.json"],
        "calibrate hand-eye": ["calibrate", "hand-eye", "--samples", f["samples"], "--camera",
                               f["camera"], "--out", f["w"] + "/he.json"],
        "calibrate poses": ["calibrate", "poses", "--camera", f["camera"], "--fixed",
                            "0,-800,400,1.57,0,0", "--mount", "0,0,40,0,0,0", "--count", "6",
                            "--out", f["w"] + "/poses.json"],
        "calibrate camera-file": ["calibrate", "camera-file", f["camera"], "--out",
                                  f["w"] + "/cam.yml"],
        "calibrate capture": ["calibrate", "capture", "--robot", "127.0.0.1", *ports.split(),
                              "--poses", f["poses"], "--camera-source", "virtual:" + f["truth"],
                              "--out", f["w"] + "/capture"],
        "calibrate studio": ["calibrate", "studio", "--out", f["w"] + "/studio2", "--poses", "6",
                             "--no-images"],
        "calibrate bench": ["calibrate", "bench", "--scenes", "2", "--poses", "6"],
        "frames": ["frames", f["plan"], "--out", f["w"] + "/frames", "--stations", "10:11"],
        "live": ["live", f["plan"], "--clock", "--display", "none", "--duration", "0.3"],
        "shoot": ["shoot", f["robot_plan"], f["script"], "--robot", "127.0.0.1", *ports.split(),
                  "--display", "none", "--out", f["w"] + "/shoot", "--no-preview"],
        "preview": ["preview", f["plan"], "--image-size", "96x64", "--out", f["w"] + "/ph.png"],
        "kinetic": ["kinetic", f["kinetic_plan"], "--display-pose",
                    "2400,0,1000,-1.2092,1.2092,-1.2092", "--exposure", "5", "--out",
                    f["w"] + "/k.json"],
        "program": ["program", f["robot_plan"], "--robot", "ur10e", "--mount", "0,0,40,0,0,0",
                    "--exposure", "20", "--servo-hz", "125", "--out", f["w"] + "/s.script"],
        "robot record": ["robot", "record", "--robot", "127.0.0.1", "--port", "1", "--duration",
                         "0.2", "--out", f["w"] + "/poses.csv"],
        "robot run": ["robot", "run", f["script"], "--robot", "127.0.0.1", *ports.split(),
                      "--timeout", "2"],
        "robot send": ["robot", "send", f["script"], "--robot", "127.0.0.1", "--port", "1"],
        "robot dashboard": ["robot", "dashboard", "play", "--robot", "127.0.0.1", "--port", "1"],
        "sim-robot": ["sim-robot", "--rtde-port", "0", "--script-port", "0", "--dashboard-port",
                      "0", "--duration", "0.3", "--quiet", "--programs", f["w"]],
        "demo": ["demo", "--model", f["model"], "--out", f["w"] + "/demo", "--planes", "2",
                 "--image-size", "96x64"],
    }


def flags_of(binary, words):
    """(flag, value type or None) from `lightpaint WORDS --help`, and the positional names."""
    text = subprocess.run([binary, *words, "--help"], capture_output=True, text=True).stdout
    flags, positionals = [], []
    section = None
    for line in text.splitlines():
        if line.startswith("Positionals:"):
            section = "pos"
        elif line.startswith("Options:"):
            section = "opt"
        m = re.match(r"^  (?:-\w,)?(--[\w-]+)(?: (TEXT|FLOAT|INT|UINT|\[[^\]]*\]|[A-Z]+))?", line)
        if section == "opt" and m and m.group(1) not in ("--help", "--version"):
            flags.append((m.group(1), m.group(2)))
        p = re.match(r"^  ([A-Z][A-Z_]*) ", line)
        if section == "pos" and p:
            positionals.append(p.group(1))
    return flags, positionals


def mutations(base, flags, positionals, work):
    """(label, argv, value) with one flag or positional replaced (or added) by each bad value.
    Number flags get every value; text flags the ones a text can be wrong by (empty, not
    UTF-8, and for outputs, unwritable)."""
    words = base[: 2 if base[0] in ("calibrate", "robot") else 1]
    rest = base[len(words):]
    out = []
    for flag, kind in flags:
        if kind is None:
            continue
        if kind == "FLOAT":
            values = NONSENSE + OTHER
        elif kind in ("INT", "UINT"):
            values = NONSENSE + OTHER + [HUGE_INT]
        else:
            values = ["", b"\xff\xfe.x"] + ([v.format(work=work) for v in UNWRITABLE] if flag in OUTPUTS else ["nan"])
        for v in values:
            argv = list(rest)
            if flag in argv:
                argv[argv.index(flag) + 1] = v
            else:
                argv += [flag, v]
            out.append((f"{' '.join(words)} {flag} {v!r}", words + argv, v))
    # Positionals: the leading non-flag words of the base's rest.
    n_pos = 0
    while n_pos < len(rest) and not str(rest[n_pos]).startswith("--") and n_pos < max(len(positionals), 1):
        n_pos += 1
    for i in range(n_pos):
        for v in ["", b"\xff\xfe.json", "/no/such/file", work, "nan"]:
            argv = list(rest)
            argv[i] = v
            out.append((f"{' '.join(words)} <{positionals[i] if i < len(positionals) else i}> {v!r}", words + argv, v))
    return out


def run_one(binary, label, argv, value, work, index):
    # Each case in a folder of its own: an output named "nan" must not become another's input.
    cwd = os.path.join(work, "case-%d" % index)
    os.makedirs(cwd, exist_ok=True)
    args = [binary] + [a if isinstance(a, bytes) else a.encode() for a in argv]
    start = time.monotonic()
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=cwd,
                         start_new_session=True)
    try:
        _, err = p.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)  # the whole session: a program that started helpers
        p.communicate()
        return label, value, "timeout", b"", time.monotonic() - start
    return label, value, p.returncode, err, time.monotonic() - start


def make_fixtures(binary, data, work):
    f = {"w": work, "model": os.path.join(data, "triceratops.off")}
    def run(*a):
        p = subprocess.run([binary, *a], capture_output=True, text=True, cwd=work)
        if p.returncode != 0:
            sys.exit(f"fixture failed: lightpaint {' '.join(a)}\n{p.stderr}")
    f["plan"] = os.path.join(work, "fixture-plan.json")
    run("plan", f["model"], "--exposure", "2", "--out", f["plan"])
    f["robot_plan"] = os.path.join(work, "fixture-robot-plan.json")
    run("plan", f["model"], "--exposure", "20", "--robot", "ur10e", "--mount", "0,0,40,0,0,0",
        "--position", "600,0,300", "--out", f["robot_plan"])
    f["kinetic_plan"] = os.path.join(work, "fixture-kinetic-plan.json")
    run("plan", f["model"], "--display", "tv-50", "--size", "600", "--exposure", "5", "--kinetic",
        "--out", f["kinetic_plan"])
    f["script"] = os.path.join(work, "fixture.script")
    run("program", f["robot_plan"], "--robot", "ur10e", "--mount", "0,0,40,0,0,0", "--exposure",
        "20", "--servo-hz", "125", "--out", f["script"])
    studio = os.path.join(work, "fixture-studio")
    run("calibrate", "studio", "--out", studio, "--poses", "8")
    f["samples"] = os.path.join(studio, "samples.json")
    f["camera"] = os.path.join(studio, "camera.json")
    f["images"] = sorted(os.path.join(studio, n) for n in os.listdir(studio) if n.endswith(".png"))
    if not os.path.exists(f["camera"]):
        run("calibrate", "camera", *f["images"], "--out", f["camera"])
    f["truth"] = os.path.join(studio, "truth.json")
    f["poses"] = os.path.join(work, "fixture-poses.json")
    run("calibrate", "poses", "--camera", f["camera"], "--fixed", "0,-800,400,1.57,0,0", "--mount",
        "0,0,40,0,0,0", "--count", "4", "--out", f["poses"])
    return f


def by_command(durations):
    total = {}
    for secs, label in durations:
        name = label.split(" -")[0].split(" <")[0]
        total[name] = round(total.get(name, 0) + secs, 1)
    return dict(sorted(total.items(), key=lambda kv: -kv[1]))


def main():
    binary, data, work = sys.argv[1], sys.argv[2], sys.argv[3]
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else os.cpu_count()
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    binary = os.path.abspath(binary)
    fixture_start = time.monotonic()
    f = make_fixtures(binary, os.path.abspath(data), work)
    fixture_s = time.monotonic() - fixture_start
    cases = []
    for name, base in base_commands(f).items():
        if only and name != only:
            continue
        words = base[: 2 if base[0] in ("calibrate", "robot") else 1]
        flags, positionals = flags_of(binary, words)
        cases += mutations(base, flags, positionals, work)
    failures, timeouts, statuses, accepted, durations = [], [], {}, [], []
    started = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run_one, binary, label, argv, value, work, i)
                   for i, (label, argv, value) in enumerate(cases)]
        for i, fut in enumerate(concurrent.futures.as_completed(futures)):
            label, value, rc, err, secs = fut.result()
            statuses[rc] = statuses.get(rc, 0) + 1
            durations.append((secs, label))
            if rc == 0 and value in NONSENSE:
                accepted.append(label)
            if sys.stderr.isatty():
                print(f"\r{i + 1}/{len(cases)}", end="", file=sys.stderr)
            if rc == "timeout":
                (failures if value in NONSENSE else timeouts).append((label, "did not finish in %d s" % TIMEOUT_S))
            elif rc < 0:
                failures.append((label, "killed by signal %s" % signal.Signals(-rc).name))
            elif rc not in (0, 1, 2):
                failures.append((label, "exit status %d: %s" % (rc, err.decode(errors="replace")[-300:])))
            elif rc != 0 and not err.strip():
                failures.append((label, "exit status %d without a message" % rc))
    if sys.stderr.isatty():
        print(file=sys.stderr)
    summary = {"cases": len(cases), "seconds": round(time.monotonic() - started, 1),
               "fixture_seconds": round(fixture_s, 1),
               "statuses": {str(k): v for k, v in sorted(statuses.items(), key=str)},
               "failures": [f"{l}: {why}" for l, why in failures],
               "long_runs_accepted": [f"{l}: {why}" for l, why in timeouts],
               "nonsense_accepted": sorted(accepted),
               "slowest": [f"{s:.1f} s {l}" for s, l in sorted(durations, reverse=True)[:25]],
               "seconds_by_command": by_command(durations)}
    print(json.dumps(summary, indent=2))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
