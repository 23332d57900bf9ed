#!/usr/bin/env python3
"""The campaign tool's controller names (read from firmware/control/controller_table.hpp)
are the compiled table's, in the same order: stewart_docs prints the compiled one."""
import os
import re
import subprocess
import sys

root, docs = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(root, "tools", "campaign"))
import campaign_spec  # noqa: E402

page = subprocess.run([docs, "controllers", os.path.join(root, "docs", "controllers.md")], check=True,
                      capture_output=True, text=True).stdout
compiled = tuple(re.findall(r"^\| (\d+) \| `([^`]+)` \|", page, re.MULTILINE))
assert compiled, "stewart_docs printed no controller table"
compiled_names = tuple(name for _, name in compiled)
assert campaign_spec.CONTROLLERS == compiled_names, (campaign_spec.CONTROLLERS, compiled_names)
# A spec naming a controller the table lacks is refused at plan time.
try:
    campaign_spec._check_weights("controllers", {"no-such-controller": 1}, campaign_spec.CONTROLLERS)
except campaign_spec.SpecError as e:  # it names the known ones
    assert "fl-lqr" in str(e), e
else:
    raise AssertionError("an unknown controller was accepted")
print("campaign controllers:", ", ".join(compiled_names))
