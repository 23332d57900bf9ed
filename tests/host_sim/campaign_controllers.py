#!/usr/bin/env python3
"""The campaign tool's controller and estimator names (read from the firmware's tables,
control/controller_table.hpp and estimation/estimator_table.hpp) are the compiled tables',
in the same order: stewart_docs prints the compiled ones."""
import os
import re
import subprocess
import sys

root, docs = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(root, "tools", "campaign"))
import campaign_spec  # noqa: E402

for what, read, known in (("controllers", campaign_spec.CONTROLLERS, "fl-lqr"),
                          ("estimators", campaign_spec.ESTIMATORS, "ekf")):
    page = subprocess.run([docs, what, os.path.join(root, "docs", f"{what}.md")], check=True, capture_output=True,
                          text=True).stdout
    compiled = tuple(re.findall(r"^\| (\d+) \| `([^`]+)` \|", page, re.MULTILINE))
    assert compiled, f"stewart_docs printed no {what} table"
    compiled_names = tuple(name for _, name in compiled)
    assert read == compiled_names, (read, compiled_names)
    # A spec naming one the table lacks is refused at plan time, naming the known ones.
    try:
        campaign_spec._check_weights(what, {"no-such-one": 1}, read)
    except campaign_spec.SpecError as e:
        assert known in str(e), e
    else:
        raise AssertionError(f"an unknown name in [{what}] was accepted")
    print(f"campaign {what}:", ", ".join(compiled_names))
