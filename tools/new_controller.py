#!/usr/bin/python3
"""A new controller from the template, in its place: its class, its parameters, its unit
test, its line in the controller table and its name in the comparison campaign.

    tools/new_controller.py NAME ["what it is, in a line"] [--root DIR]

NAME is what stewartctl, the HMI and stewart_sim call it (lowercase letters, digits and
'-', starting with a letter). It writes
    firmware/control/controllers/<member>_controller.hpp    the class (a PD to start from)
    firmware/params/controllers/<member>.hpp                its parameters
    tests/control/<member>_controller_test.cpp              its unit test
and adds its line (the next free id) to firmware/control/controller_table.hpp, its include
to controller_bank.hpp, its test to tests/control/CMakeLists.txt and its name to
tools/campaign/specs/controllers.toml (whose runs it raises by 150). docs/controllers.md is
the guide that goes on from there. Nothing is written unless all of it can be: a name that
is taken, or a file that is already there, changes nothing. Exit 0, or 2 with the reason.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PLATFORMS_PER_CONTROLLER = 150  # tools/campaign/specs/controllers.toml


def fail(msg):
    print(f"new_controller: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("name")
    ap.add_argument("about", nargs="?", default=None)
    ap.add_argument("--root", default=os.path.dirname(HERE), help="the repository (default: this one)")
    a = ap.parse_args(argv[1:])
    name = a.name
    if not re.fullmatch(r"[a-z][a-z0-9-]{1,23}", name) or name.endswith("-") or "--" in name:
        fail(f"'{name}': lowercase letters, digits and single '-', starting with a letter, 2 to 24 characters")
    member = name.replace("-", "_")
    cls = "".join(p.capitalize() for p in member.split("_")) + "Controller"
    macro = f"STEWART_{member.upper()}_PARAMS"
    about = a.about or f"{name}: a PD on the pose error through the model's inverse dynamics (from the template)"
    if '"' in about or "\\" in about:
        fail("the line saying what it is may not hold a quote or a backslash")

    root = a.root
    table_path = os.path.join(root, "firmware", "control", "controller_table.hpp")
    bank_path = os.path.join(root, "firmware", "control", "controller_bank.hpp")
    cmake_path = os.path.join(root, "tests", "control", "CMakeLists.txt")
    spec_path = os.path.join(root, "tools", "campaign", "specs", "controllers.toml")
    files = {
        os.path.join(root, "firmware", "control", "controllers", f"{member}_controller.hpp"): "controller.hpp.in",
        os.path.join(root, "firmware", "params", "controllers", f"{member}.hpp"): "controller_params.hpp.in",
        os.path.join(root, "tests", "control", f"{member}_controller_test.cpp"): "controller_test.cpp.in",
    }
    table, bank, cmake, spec = (read(p) for p in (table_path, bank_path, cmake_path, spec_path))

    rows = re.findall(r'^\s*X\((\d+), (\w+), (\w+), "([^"]+)"', table, re.M)
    if not rows:
        fail(f"{table_path}: no STEWART_CONTROLLERS list")
    if name in (r[3] for r in rows) or member in (r[1] for r in rows) or cls in (r[2] for r in rows):
        fail(f"'{name}' is taken: the table has {', '.join(r[3] for r in rows)}")
    for path in files:
        if os.path.exists(path):
            fail(f"{path} is already there")
    next_id = max(int(r[0]) for r in rows) + 1

    # The table: the parameters' include after the last one, the row after the last row.
    includes = list(re.finditer(r'^#include "params/controllers/\w+\.hpp"\n', table, re.M))
    last_rows = re.search(r"(\n    STEWART_\w+\))\n\nnamespace stewart::control", table)
    if not includes or last_rows is None:
        fail(f"{table_path}: not the layout this tool knows (an include per parameter list, rows ending in their list)")
    at = includes[-1].end()
    table = table[:at] + f'#include "params/controllers/{member}.hpp"\n' + table[at:]
    last_rows = re.search(r"(\n    STEWART_\w+\))\n\nnamespace stewart::control", table)
    row = (f' \\\n  X({next_id}, {member}, {cls}, "{name}", \\\n    "{about}", \\\n    {macro})')
    table = table[:last_rows.end(1)] + row + table[last_rows.end(1):]

    incs = list(re.finditer(r'^#include "control/controllers/\w+_controller\.hpp"\n', bank, re.M))
    if not incs:
        fail(f"{bank_path}: no controller includes")
    bank = bank[:incs[-1].end()] + f'#include "control/controllers/{member}_controller.hpp"\n' + bank[incs[-1].end():]

    m = re.search(r"(add_executable\(control_tests[^)]*?)\)", cmake)
    if m is None:
        fail(f"{cmake_path}: no control_tests")
    cmake = cmake[:m.end(1)] + f"\n                             {member}_controller_test.cpp" + cmake[m.end(1):]

    ctl = re.search(r"^\[controllers\]\n((?:[\w-]+ = \d+\n)+)", spec, re.M)
    runs = re.search(r"^runs = (\d+)$", spec, re.M)
    if ctl is None or runs is None:
        fail(f"{spec_path}: no [controllers] table or runs")
    spec = spec[:ctl.end(1)] + f"{name} = 1\n" + spec[ctl.end(1):]
    spec = spec[:runs.start(1)] + str(int(runs.group(1)) + PLATFORMS_PER_CONTROLLER) + spec[runs.end(1):]

    subst = {"@NAME@": name, "@MEMBER@": member, "@CLASS@": cls, "@MACRO@": macro}
    for path, template in files.items():
        text = read(os.path.join(HERE, "templates", template))
        for k, v in subst.items():
            text = text.replace(k, v)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    for path, text in ((table_path, table), (bank_path, bank), (cmake_path, cmake), (spec_path, spec)):
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    # In the project's style, where clang-format is there (make format does it later otherwise).
    if shutil.which("clang-format"):
        cxx = [p for p in files if not p.endswith(".txt")] + [table_path, bank_path]
        subprocess.run(["clang-format", "-i"] + cxx,
                       check=False)
    print(f"{name}: id {next_id}, class {cls}, parameters {macro} (link ids {200 + 20 * next_id}..)")
    for path in files:
        print(f"  wrote {os.path.relpath(path, root)}")
    print("  added it to controller_table.hpp, controller_bank.hpp, tests/control/CMakeLists.txt and "
          "tools/campaign/specs/controllers.toml")
    print("next: docs/controllers.md, \"Your own controller\"")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
