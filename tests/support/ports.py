"""What the test scripts under tests/ share: a port to start a twin or a listener on.

Imported after `sys.path.insert(0, <tests/support>)`; the Python client's own tests
(python/tests) and the tools stay free of it, as they run without the repository's tests.
"""

import socket


def free_port(kind=socket.SOCK_DGRAM):
    """A loopback port the kernel just gave out: free a moment ago, taken straight after by
    whatever the test starts (a race only with another program doing the same)."""
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
