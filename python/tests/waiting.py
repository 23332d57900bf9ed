"""What the tests against a live platform wait for."""
import time


def wait_mode(p, mode, timeout_s=20.0):
    """The platform's status once it is in `mode`; an AssertionError after timeout_s."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        s = p.status()
        if s is not None and s["mode"] == mode:
            return s
        time.sleep(0.05)
    raise AssertionError(f"not {mode} within {timeout_s} s: {p.status() and p.status()['mode']}")
