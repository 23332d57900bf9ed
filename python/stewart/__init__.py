"""stewart: the Stewart platform from Python, on the station's own link code.

    import stewart
    with stewart.connect(twin=True) as p:        # or udp="192.168.1.50:5005", serial="/dev/ttyUSB0"
        p.arm()
        p.goto([0, 0, 0.40, 0, 0, 0.05], duration_s=3)
        f = p.frames(200)                         # the last 200 telemetry frames, as numpy arrays
        print(f["estimate"][-1, :6])
    # leaving the block disarms (an exception or Ctrl-C included)

Commands the platform refuses raise NackError with its reason and what it means; a
command that gets no answer raises LinkError. The link, its signing and its recordings
are the station's C++ (stewartctl's), compiled into stewart._stewart.
"""
import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

from . import _stewart
from . import motion  # noqa: F401  (stewart.motion: the motion sources)

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["connect", "Platform", "NackError", "LinkError", "read_recording", "inverse_kinematics", "home_pose",
           "check", "reach", "CONTROLLERS", "ESTIMATORS", "AXES"]

CONTROLLERS = tuple(_stewart.CONTROLLERS)
ESTIMATORS = tuple(_stewart.ESTIMATORS)
AXES = ("x", "y", "z", "roll", "pitch", "yaw")
ZYNQ_BAUD = 921600


class NackError(Exception):
    """The platform refused a command: `command`, `reason` (the link's name for it) and
    `meaning` (in words)."""

    def __init__(self, command, reason, meaning):
        super().__init__(f"{command}: refused, {reason} ({meaning})")
        self.command, self.reason, self.meaning = command, reason, meaning


class LinkError(Exception):
    """A command got no answer (timeout) or could not be sent."""


def _checked(outcome):
    if outcome["result"] == "ack":
        return outcome
    if outcome["result"] == "nack":
        raise NackError(outcome["command"], outcome["reason"], outcome["meaning"])
    raise LinkError(f"{outcome['command']}: {outcome['result'].replace('_', ' ')}")


def _stewart_sim():
    """The simulator a twin runs: $STEWART_SIM, else the one of the build this package came
    from (also when pip installed it elsewhere), else stewart_sim on PATH."""
    if os.environ.get("STEWART_SIM"):
        return os.environ["STEWART_SIM"]
    try:
        from ._built import SIMULATOR
    except ImportError:  # a package folder copied without it
        SIMULATOR = ""
    return SIMULATOR if SIMULATOR and os.access(SIMULATOR, os.X_OK) else ""


def connect(udp: Optional[str] = None, serial: Optional[str] = None, twin: bool = False, *,
            shared: Optional[str] = None, baud: int = ZYNQ_BAUD,
            twin_args: Iterable[str] = (), key_file: Optional[str] = None, insecure: bool = False,
            timeout_s: float = 2.0, buffer: int = 1000) -> "Platform":
    """A Platform over exactly one link: `udp` "HOST:PORT" (the myRIO, a twin), `serial` a
    device (the Zynq), or `twin=True` to start the real-time twin for this program (with
    `twin_args`, more stewart_sim options), or `shared` "HOST:PORT" to join the platform a
    `stewartctl serve` on this machine shares (serve --share; "127.0.0.1:14660" by default)
    with its HMI and other programs. Commands are signed with `key_file` (default: the
    operator's, as stewartctl's); a twin started without one gets a key for this session
    only; on a shared session serve signs them. `buffer` telemetry frames are kept (100 a
    second)."""
    return Platform(_stewart.Platform(udp or "", serial or "", shared or "", int(baud), bool(twin), [str(a) for a in twin_args],
                                      _stewart_sim() if twin else "", key_file or "", bool(insecure),
                                      float(timeout_s), int(buffer)))


class Platform:
    """One platform, attached: the heartbeat runs in the background while this is open."""

    def __init__(self, native: "_stewart.Platform") -> None:
        self._p = native

    # -- the link -------------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The link, as stewartctl names it ("udp 127.0.0.1:40321")."""
        return self._p.name

    def close(self) -> None:
        """Stops the heartbeat (the platform stops by itself after its link-loss timeout)
        and a recording in progress."""
        self._p.close()

    def __enter__(self) -> "Platform":
        return self

    def __exit__(self, kind: Any, value: Any, trace: Any) -> bool:
        # Leaving the block disarms, whatever ended it; a refused disarm (not armed) is fine.
        if not self._p.closed:
            try:
                self._p.simple("disarm")
            finally:
                self._p.close()
        return False

    # -- commands ---------------------------------------------------------------------------
    def arm(self) -> Dict[str, Any]:
        """IDLE -> RUN, holding where the platform is."""
        return _checked(self._p.simple("arm"))

    def disarm(self) -> Dict[str, Any]:
        """Taken from any program on a shared session, in control or not."""
        return _checked(self._p.simple("disarm"))

    def take_control(self, take_over: bool = False) -> Dict[str, Any]:
        """On a shared session, be the program in control: refused (NackError
        not_in_control) while another program or an HMI tab has it, unless `take_over`. A
        program's first command that needs control takes it when no one has it. On a
        platform's own link, acked: the one program there is always in control."""
        return _checked(self._p.take_control(bool(take_over)))

    def release_control(self) -> Dict[str, Any]:
        """On a shared session, no longer in control (NackError not_in_control if it was not)."""
        return _checked(self._p.simple("release_control"))

    def hold(self) -> Dict[str, Any]:
        return _checked(self._p.simple("hold"))

    def clear_faults(self) -> Dict[str, Any]:
        return _checked(self._p.simple("clear_faults"))

    def goto(self, pose: Sequence[float], duration_s: float, wait: bool = True) -> Dict[str, Any]:
        """Moves to `pose` (x y z in m, roll pitch yaw in rad) in `duration_s`; with `wait`,
        returns once it stands still within 2 mm and 0.2 degrees (as stewartctl goto does),
        with "arrived", "standing_still", "error_m" and "error_rad"."""
        pose = [float(v) for v in pose]
        out = _checked(self._p.goto(pose, float(duration_s)))
        if wait:
            out.update(self._p.wait_arrived(pose, float(duration_s) + 10.0))
        return out

    def move(self, delta: Sequence[float], frame: str = "work", duration_s: float = 2.0,
             wait: bool = True) -> Dict[str, Any]:
        """A relative move from where the platform is told to be (its reference): dx dy dz in
        m and droll dpitch dyaw in rad, along and about the work frame's axes ("work") or the
        tool frame's as they are now ("tool"), turning about the pivot (docs/frames.md). The
        goto's "target" (a user pose) is in the result; `wait` as for goto."""
        out = _checked(self._p.move([float(v) for v in delta], frame, float(duration_s)))
        target = [float(v) for v in out["target"]]
        if wait:
            out.update(self._p.wait_arrived(target, float(duration_s) + 10.0))
        return out

    def run(self, scenario: str) -> Dict[str, Any]:
        """A built-in scenario: hold, step, sine or sine-paper."""
        return _checked(self._p.run(scenario))

    def stream(self, t: Sequence[float], poses: Any, smoothing: float = 0.0) -> Dict[str, Any]:
        """Streams a trajectory given as arrays, as stewartctl stream streams a file: times
        `t` (s, increasing, at least 4) and `poses` (n x 6: m, rad), its rates and
        accelerations from the same smoothing spline (`smoothing` 0 interpolates). Arms
        first if IDLE; returns once the platform's time has passed the end. A refused point
        raises NackError; a platform that left RUN on the way returns "stopped"."""
        import numpy as np
        t = np.asarray(t, dtype=float).reshape(-1)
        poses = np.asarray(poses, dtype=float)
        if poses.shape != (t.size, 6):
            raise ValueError(f"stream wants poses of shape ({t.size}, 6), got {poses.shape}")
        s = self.status()
        if s is not None and s["mode"] == "idle":
            self.arm()
        r = self._p.stream(np.column_stack([t, poses]), float(smoothing))
        if r["result"] == "failed":  # "the point at 1.250 s: nack: too_fast (its meaning)", or no answer
            import re
            m = re.match(r"(the point at [0-9.]+ s): nack: (\w+) \((.*)\)$", r["failure"])
            if m:
                raise NackError(f"stream, {m.group(1)}", m.group(2), m.group(3))
            raise LinkError(f"stream: {r['failure']}")
        return r

    def calibrate(self, save: bool = True, timeout_s: float = 180.0) -> Dict[str, Any]:
        """Finds every pot's ends (IDLE only), as stewartctl calibrate does, and waits until
        the routine has ended: telemetry's "calibration" (phase "passed", "failed" or
        "aborted", with each leg's result and codes). `save` keeps what a pass finds."""
        import time
        _checked(self._p.calibrate(bool(save)))
        end = time.monotonic() + timeout_s
        started = False
        while time.monotonic() < end:
            s = self.status()
            phase = s["calibration"]["phase"] if s else "none"
            started = started or (s is not None and s["mode"] == "calibrate")
            if started and s["mode"] != "calibrate" and phase in ("passed", "failed", "aborted"):
                return s["calibration"]
            time.sleep(0.05)
        raise LinkError(f"calibrate: not ended within {timeout_s} s")

    def select_controller(self, name: str) -> Dict[str, Any]:
        """IDLE only; `CONTROLLERS` are the firmware's."""
        return _checked(self._p.select_controller(name))

    def select_estimator(self, name: str) -> Dict[str, Any]:
        return _checked(self._p.select_estimator(name))

    # -- parameters -------------------------------------------------------------------------
    def params(self) -> List[Dict[str, Any]]:
        """The platform's parameter table: name, id, value, default, range, unit, modes."""
        return self._p.params()

    def get_param(self, name: str) -> float:
        return _checked(self._p.param_get(name))["value"]

    def set_param(self, name: str, value: float) -> Dict[str, Any]:
        """As the platform's store sets it: refused out of its range or mode (NackError)."""
        return _checked(self._p.param_set(name, float(value)))

    # -- telemetry --------------------------------------------------------------------------
    def status(self) -> Optional[Dict[str, Any]]:
        """The latest telemetry frame as stewartctl status --json has it (None before one)."""
        return self._p.status()

    def frames(self, n: int = 0) -> Dict[str, Any]:
        """The last `n` frames kept (all with 0), oldest first: "t" (s since boot),
        "estimate" and "reference" [n x 12] (pose, then Euler rates), "legs_m", "duty",
        "force_n" [n x 6], "mode", "controller", "estimator", "faults", "seq"; and
        "received" (frames so far) and "lost" (gaps in the platform's numbering)."""
        return self._p.frames(int(n))

    @property
    def received(self) -> int:
        return self._p.received

    def next_frame(self, timeout_s: float = 1.0) -> Optional[Dict[str, Any]]:
        """The first telemetry frame after the one this last returned (the newest, if
        several came), waiting up to timeout_s; None if none came. A dict: "time_ms" (the
        platform's clock: what an offboard setpoint answers), "seq", "host_s" (when this
        program had it, time.monotonic's clock), "mode", "scenario", "faults", "estimate" and
        "reference" (12), "legs_m", "duty", "force_n" (6), and the offboard round trip the
        platform reports: "offboard_frame_ms" (of the setpoint last applied), "offboard_arrival_ms"
        (from that frame until the setpoint arrived) and "offboard_latency_ms" (until the fast
        loop took it)."""
        return self._p.next_frame(float(timeout_s))

    def frames_as_they_come(self, timeout_s: float = 1.0) -> Iterable[Dict[str, Any]]:
        """next_frame() in a loop: every frame as it comes, until one fails to come within
        timeout_s."""
        while True:
            f = self.next_frame(timeout_s)
            if f is None:
                return
            yield f

    # -- offboard control -----------------------------------------------------------------
    def offboard_legs(self, frame_ms: int, legs_m: Sequence[float], leg_rate: Optional[Sequence[float]] = None,
                      duty_ff: Optional[Sequence[float]] = None) -> None:
        """Commands the legs from this program (offboard control, docs/python.md): targets
        (m), their rates (m/s) and a duty feed-forward (-1..1), answering the frame whose
        time_ms is frame_ms. Sent without waiting for the answer; a refusal of an earlier
        setpoint raises NackError here (and this one is not sent)."""
        self._offboard("legs", frame_ms, legs_m, leg_rate, duty_ff)

    def offboard_pose(self, frame_ms: int, pose: Sequence[float], rate: Optional[Sequence[float]] = None,
                      force_n: Optional[Sequence[float]] = None) -> None:
        """Commands a pose (m, rad), its rate and the legs' force feed-forward (N) from this
        program, as offboard_legs does the legs."""
        self._offboard("pose", frame_ms, pose, rate, force_n)

    def _offboard(self, kind: str, frame_ms: int, a: Any, b: Any, c: Any) -> None:
        zeros = [0.0] * 6
        refused = self._p.offboard(kind, int(frame_ms), a, zeros if b is None else b, zeros if c is None else c)
        if refused is not None:
            raise NackError(f"{refused['command']} (frame {refused['frame_ms']})", refused["reason"],
                            refused["meaning"])

    def record(self, path: PathLike) -> None:
        """Records the link (both directions) to an MCAP file until stop_recording()."""
        self._p.record(os.fspath(path))

    def stop_recording(self) -> int:
        """Closes the recording; the number of messages in it."""
        return self._p.stop_recording()


def inverse_kinematics(pose: Sequence[float], profile: str = "default") -> "Any":
    """The legs' lengths (m) at `pose` on a profile's geometry: the firmware's own inverse
    kinematics, for a host controller in joint space."""
    return _stewart.inverse_kinematics([float(v) for v in pose], profile)


def home_pose(profile: str = "default") -> "Any":
    """The home pose (m, rad) of a profile's geometry: where a platform boots."""
    return _stewart.home_pose(profile)


def check(pose: Sequence[float], profile: str = "default", from_pose: Optional[Sequence[float]] = None,
          duration_s: float = 2.0, frames: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """Can the platform go there? The firmware's own check of a pose (or, with `from_pose`,
    of a goto's whole path in `duration_s`): "ok", and if not the "limit", "leg", "value",
    "bound", "over", "at" (along the path) and the same in words ("text"), with every joint's
    tilt. The poses are in the base frame, or in `frames`: a frame's "user_frames"
    (Platform.next_frame()) or the frames' parameters by name ({"pivot_x_m": 0.1}). Needs no
    platform: the same function the firmware runs."""
    frm = [] if from_pose is None else [float(v) for v in from_pose]
    return _stewart.check([float(v) for v in pose], profile, frm, float(duration_s), frames)


def reach(pose: Sequence[float], along: str, profile: str = "default",
          frames: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """How far from `pose` the platform reaches along one axis ("x" .. "yaw", "-x" the
    other way): "distance" (m or rad) and the "limit" that ends it, found by the firmware's
    own check; in `frames` as check takes them."""
    return _stewart.reach([float(v) for v in pose], along, profile, frames)


def rotation(roll: float, pitch: float, yaw: float) -> "Any":
    """R = Rz(yaw) Ry(pitch) Rx(roll) (3 x 3), the firmware's: a vector in the platform's
    frame seen in the base's."""
    return _stewart.rotation(float(roll), float(pitch), float(yaw))


def read_recording(path: PathLike) -> Dict[str, Any]:
    """Every telemetry frame of a recording (stewartctl --record, stewart_sim --out's
    run.mcap, Platform.record) as the columns Platform.frames gives."""
    return _stewart.read_recording(os.fspath(path))
