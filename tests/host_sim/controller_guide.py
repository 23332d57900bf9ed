#!/usr/bin/python3
"""The guide of docs/controllers.md ("Your own controller, in one sitting"), followed as a
reader would: the commands of its marked block, in order, on a copy of the repository with
a configured host build. Each must exit 0, and then: the new controller's unit tests pass,
it tracks the step on the SIL without a fault, and the regenerated docs list it and its
parameters. A guide whose commands no longer work fails here.

    controller_guide.py REPO WORKDIR
"""
import json
import os
import re
import shutil
import subprocess
import sys

MARK = "<!-- the guide's test (tests/host_sim/controller_guide.py) runs the commands of the next block"


def fail(msg):
    sys.exit(f"FAIL: {msg}")


def check(cond, what):
    if not cond:
        fail(what)
    print(f"ok   {what}")


repo, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
page = open(os.path.join(repo, "docs", "controllers.md"), encoding="utf-8").read()
at = page.find(MARK)
check(at >= 0, "the guide marks its commands")
block = re.search(r"```\n(.*?)```", page[at:], re.S)
check(block is not None, "a block of commands follows the mark")
commands = [line for line in block.group(1).splitlines() if line.strip()]
check(len(commands) >= 4, f"{len(commands)} commands")

# The repository as a clone has it (tracked files only), and its host build configured, as
# `make sim` leaves it. ccache with the copy as its base directory finds the objects of
# the files the guide does not touch.
shutil.rmtree(work, ignore_errors=True)
copy = os.path.join(work, "repo")
files = subprocess.run(["git", "-C", repo, "ls-files", "-z"], capture_output=True, check=True).stdout.split(b"\0")
for f in files:
    if not f:
        continue
    src, dst = os.path.join(repo, f.decode()), os.path.join(copy, f.decode())
    if os.path.isfile(src):
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)
env = dict(os.environ, CCACHE_BASEDIR=copy)
configure = subprocess.run(["cmake", "--preset", "host"], cwd=copy, env=env, capture_output=True, text=True)
check(configure.returncode == 0, "the copy's host build configures" + ("" if configure.returncode == 0 else
                                                                       "\n" + configure.stderr[-2000:]))

outputs = []
for cmd in commands:
    p = subprocess.run(["bash", "-c", cmd], cwd=copy, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"`{cmd}` exited {p.returncode}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    print(f"ok   `{cmd}`")
    outputs.append(p.stdout)

tests = next((o for c, o in zip(commands, outputs) if "control_tests" in c and "gtest_filter" in c), "")
check(re.search(r"\[  PASSED  \] [3-9]\d* tests?", tests) is not None, "the new controller's unit tests pass")
summary = json.load(open(os.path.join(copy, "out", "my-pd", "summary.json")))
check(summary["controller"] == "my-pd", "the SIL ran the new controller")
check(summary["ok"] and not summary["unexpected_faults"], "it ran the step to the end without a fault")
check(summary["e_t_final"] < 0.01, f"and ended it within 0.01 (e_t_final {summary['e_t_final']:.5f})")
docs = open(os.path.join(copy, "docs", "controllers.md"), encoding="utf-8").read()
check(re.search(r"^\| 4 \| `my-pd` \| .*`my_pd_kp_translation`", docs, re.M) is not None,
      "the docs' table lists it with its parameters")
params = open(os.path.join(copy, "docs", "parameters.md"), encoding="utf-8").read()
check("| 280 | my_pd_kp_translation |" in params, "its parameters are in docs/parameters.md (ids from 280)")
spec = open(os.path.join(copy, "tools", "campaign", "specs", "controllers.toml"), encoding="utf-8").read()
check(re.search(r"^my-pd = 1$", spec, re.M) and re.search(r"^runs = 750$", spec, re.M),
      "the comparison runs it too (150 platforms more)")
again = subprocess.run([sys.executable, "tools/new_controller.py", "my-pd"], cwd=copy, capture_output=True, text=True)
check(again.returncode == 2 and "taken" in again.stderr, "a name that is taken is refused")
print("all passed")
