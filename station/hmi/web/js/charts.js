// Strip charts (uPlot) of every telemetry frame, at the platform's rate: pose against
// reference per axis, leg lengths, duties, e_t, and the loops' timing. Pause stops the
// drawing (the frames are still kept), the window chooses how much is shown, a legend
// entry hides its signal.
import uPlot from '/vendor/uplot/dist/uPlot.esm.js';
import { el, RAD } from './ui.js';

const KEEP_S = 60;          // the longest window
const RATE_HZ = 100;        // the platform's telemetry rate; more is kept if it sends more
const CAP = KEEP_S * RATE_HZ * 2;
const AXIS_COLORS = ['#f85149', '#3fb950', '#4493f8'];
const LEG_COLORS = ['#f85149', '#d29922', '#3fb950', '#39c5cf', '#4493f8', '#bc8cff'];

function poseSeries(names, unit) {
  const s = [];
  names.forEach((n, i) => s.push({ label: n, stroke: AXIS_COLORS[i], width: 1.5, unit }));
  names.forEach((n, i) => s.push({ label: `${n} ref`, stroke: AXIS_COLORS[i], width: 1, dash: [5, 4], unit }));
  return s;
}

// What each chart plots: its series and how to read them from a telemetry frame.
const CHARTS = [
  { key: 'position', title: 'Position from home (mm): estimate, reference dashed', series: poseSeries(['x', 'y', 'z'], 'mm'),
    read: (t, home) => [0, 1, 2].map((i) => (t.pose[i] - home[i]) * 1e3).concat([0, 1, 2].map((i) => (t.reference[i] - home[i]) * 1e3)) },
  { key: 'attitude', title: 'Attitude (°): estimate, reference dashed', series: poseSeries(['roll', 'pitch', 'yaw'], '°'),
    read: (t) => [3, 4, 5].map((i) => t.pose[i] * RAD).concat([3, 4, 5].map((i) => t.reference[i] * RAD)) },
  { key: 'legs', title: 'Leg lengths (mm)', series: LEG_COLORS.map((c, i) => ({ label: `leg ${i + 1}`, stroke: c, width: 1.2 })),
    read: (t) => t.legs_m.map((v) => v * 1e3) },
  { key: 'duty', title: 'Duties (% of full)', series: LEG_COLORS.map((c, i) => ({ label: `leg ${i + 1}`, stroke: c, width: 1.2 })),
    read: (t) => t.duty_q15.map((v) => (v * 100) / 32768) },
  { key: 'et', title: 'e_t × 1000: |estimate − reference| over pose and rates', series: [{ label: 'e_t × 1000', stroke: '#d29922', width: 1.5 }],
    read: (t) => {
      let s = 0;
      for (let i = 0; i < 6; i++) {
        s += (t.pose[i] - t.reference[i]) ** 2 + (t.pose_rate[i] - t.reference_rate[i]) ** 2;
      }
      return [Math.sqrt(s) * 1e3];
    } },
  { key: 'timing', title: 'Loop timing (µs)', series: [
    { label: 'fast last', stroke: '#39c5cf', width: 1.2 }, { label: 'fast max', stroke: '#39c5cf', width: 1, dash: [4, 3] },
    { label: 'slow last', stroke: '#bc8cff', width: 1.2 }, { label: 'slow max', stroke: '#bc8cff', width: 1, dash: [4, 3] }],
    read: (t) => [t.fast_ns.last / 1e3, t.fast_ns.max / 1e3, t.slow_ns.last / 1e3, t.slow_ns.max / 1e3] },
];

export class Charts {
  constructor(container, picks) {
    this.home = [0, 0, 0, 0, 0, 0];
    this.windowS = 10;
    this.paused = false;
    this.n = 0;
    this.time = new Float64Array(CAP);
    this.dirty = false;
    this.charts = CHARTS.map((spec) => {
      const box = el('div', { class: 'chart', 'data-chart': spec.key });
      container.append(box);
      const cols = spec.series.map(() => new Float64Array(CAP));
      const plot = new uPlot({
        title: spec.title, width: 400, height: 190,
        scales: { x: { time: false } },
        axes: [{ stroke: '#8b95a3', grid: { stroke: '#2e3640' }, ticks: { stroke: '#2e3640' }, label: 's', labelSize: 14, size: 30 },
               { stroke: '#8b95a3', grid: { stroke: '#2e3640' }, ticks: { stroke: '#2e3640' }, size: 55 }],
        legend: { live: false },
        cursor: { drag: { x: false, y: false } },
        series: [{ label: 't' }, ...spec.series.map((s) => ({ ...s, points: { show: false } }))],
      }, [[], ...spec.series.map(() => [])], box);
      const pick = el('label', {}, el('input', { type: 'checkbox', checked: '' }), ` ${spec.key}`);
      pick.querySelector('input').addEventListener('change', (e) => { box.hidden = !e.target.checked; this.resize(); });
      picks.append(pick);
      return { spec, box, cols, plot };
    });
    new ResizeObserver(() => this.resize()).observe(container);
  }

  resize() {
    for (const c of this.charts) {
      if (c.box.hidden) continue;
      const w = c.box.clientWidth - 8;
      if (w > 50 && Math.abs(w - c.plot.width) > 2) c.plot.setSize({ width: w, height: 190 });
    }
    this.dirty = true;
  }

  clear() {
    this.n = 0;
    this.dirty = true;
  }

  push(t) {
    if (this.n === CAP) {
      // Keep the newest half: one copy per KEEP_S seconds.
      const half = CAP / 2;
      this.time.copyWithin(0, half);
      for (const c of this.charts) for (const col of c.cols) col.copyWithin(0, half);
      this.n = half;
    }
    const x = t.time_ms / 1000;
    if (this.n > 0 && x < this.time[this.n - 1]) this.clear();  // the platform restarted
    this.time[this.n] = x;
    for (const c of this.charts) {
      const v = c.spec.read(t, this.home);
      for (let k = 0; k < v.length; k++) c.cols[k][this.n] = Number.isFinite(v[k]) ? v[k] : NaN;
    }
    this.n++;
    this.dirty = true;
  }

  // Draws the window ending at the newest frame; true when it drew.
  render() {
    if (this.paused || !this.dirty || this.n === 0) return false;
    this.dirty = false;
    const end = this.time[this.n - 1];
    let lo = 0, hi = this.n - 1;
    while (lo < hi) {  // the first frame inside the window
      const mid = (lo + hi) >> 1;
      if (this.time[mid] < end - this.windowS) lo = mid + 1; else hi = mid;
    }
    const x = this.time.subarray(lo, this.n);
    for (const c of this.charts) {
      if (c.box.hidden) continue;
      c.plot.batch(() => {
        c.plot.setData([x, ...c.cols.map((col) => col.subarray(lo, this.n))]);
        c.plot.setScale('x', { min: end - this.windowS, max: end });
      });
    }
    return true;
  }
}
