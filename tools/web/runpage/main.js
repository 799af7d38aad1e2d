// The animated run page: replays the side view of the robot (points computed by `stride page`
// with the planar model) and moves a time cursor over the main signals. Everything it needs is in
// the JSON of <script id="stride-run-data">; it loads nothing at view time.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './style.css';

const STATE_NAMES = ['hold', 'touchdown', 'walking', 'stopped', 'fallen'];
const SIDES = ['right', 'left'];
const COLORS = { right: '#1f77b4', left: '#ff7f0e' };

const data = JSON.parse(document.getElementById('stride-run-data').textContent);
const n = data.t.length;
const t0 = data.t[0];
const t1 = data.t[n - 1];
const dt = n > 1 ? (t1 - t0) / (n - 1) : 1;

const canvas = document.getElementById('robot');
const ctx = canvas.getContext('2d');
const playButton = document.getElementById('play');
const scrub = document.getElementById('scrub');
const speedSelect = document.getElementById('speed');
const timeLabel = document.getElementById('time');
const stateLabel = document.getElementById('state');

const view = { time: t0, playing: false, speed: 1, lastWall: null };

document.getElementById('title').textContent = data.scenario;
document.title = `${data.scenario}: stride run page`;
document.getElementById('rate').textContent = String(data.rate_hz);
const s = data.summary || {};
const fmt = (v, d) => (typeof v === 'number' ? v.toFixed(d) : 'n/a');
// summary.json's outcome (walked, fell, fault, interrupted); older run folders only say `fell`.
const outcome = s.outcome ?? (s.fell ? 'fell' : 'walked');
const why = outcome === 'walked' || !s.outcome_reason ? '' : ` (${s.outcome_reason})`;
document.getElementById('subtitle').textContent =
  `${data.description ? `${data.description}. ` : ''}` +
  `${outcome === 'walked' || outcome === 'interrupted' ? outcome : outcome.toUpperCase()}${why}: ` +
  `${fmt(s.duration_s, 1)} s, ${s.steps ?? 'n/a'} steps, v = ${fmt(s.mean_velocity_mps, 3)} m/s ` +
  `(desired ${fmt(s.velocity_desired_mps, 3)}), step ${fmt(s.step_length_mean_m, 3)} m`;
scrub.max = String(n - 1);

// --- sampling -------------------------------------------------------------------------------

/** Index below `time` and the fraction towards the next sample. */
function locate(time) {
  const f = Math.min(Math.max((time - t0) / dt, 0), n - 1);
  const i = Math.min(Math.floor(f), n - 1);
  return [i, i + 1 < n ? f - i : 0];
}
const lerp = (arr, i, a) => (a > 0 ? arr[i] + a * (arr[i + 1] - arr[i]) : arr[i]);

// --- side view ------------------------------------------------------------------------------

const terrain = data.terrain;
const footRadius = data.robot.foot_radius_m;
const pxPerM = 450; // 2.1 m of track across the 960 px canvas, 0.67 m above the ground
const groundY = 300; // canvas y of z = 0

function materialColor(m) {
  const palette = ['#c8b88a', '#9c9c9c', '#b5653b', '#d8c27a', '#8fae6b', '#9a7fb0'];
  return m < 0 ? '#bbbbbb' : palette[m % palette.length];
}

function drawTerrain(toX, toY, xmin, xmax) {
  const depth = terrain.depth_m;
  ctx.fillStyle = '#cfcfcf';
  ctx.fillRect(0, toY(terrain.boxes.length ? -depth : 0), canvas.width, canvas.height);
  for (const [x, z, hx, hz, m] of terrain.boxes) {
    if (x + hx < xmin || x - hx > xmax) continue;
    ctx.fillStyle = materialColor(m);
    ctx.fillRect(toX(x - hx), toY(z + hz), 2 * hx * pxPerM, 2 * hz * pxPerM);
    if (m >= 0 && terrain.materials[m]) {
      ctx.fillStyle = '#333';
      ctx.font = '12px sans-serif';
      ctx.fillText(terrain.materials[m].replace(/_/g, ' '), toX(x - hx) + 4, toY(z - hz) - 4);
    }
  }
  for (const [x, z, r, m] of terrain.grains) {
    if (x + r < xmin || x - r > xmax) continue;
    ctx.fillStyle = materialColor(m);
    ctx.strokeStyle = '#666';
    ctx.beginPath();
    ctx.arc(toX(x), toY(z), Math.max(r * pxPerM, 1), 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  }
  ctx.strokeStyle = '#555';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(0, toY(0));
  ctx.lineTo(canvas.width, toY(0));
  ctx.stroke();
  // Distance ticks every 0.1 m so the motion along the track is visible.
  ctx.fillStyle = '#555';
  ctx.font = '11px sans-serif';
  for (let x = Math.ceil(xmin * 10) / 10; x <= xmax; x += 0.1) {
    const px = toX(x);
    ctx.fillRect(px, toY(0), 1, 6);
    if (Math.round(x * 10) % 5 === 0) ctx.fillText(`${(Math.abs(x) < 1e-9 ? 0 : x).toFixed(1)} m`, px + 2, toY(0) + 16);
  }
}

function arrow(x0, y0, x1, y1, color) {
  const a = Math.atan2(y1 - y0, x1 - x0);
  ctx.strokeStyle = color;
  ctx.fillStyle = color;
  ctx.lineWidth = 3;
  ctx.beginPath();
  ctx.moveTo(x0, y0);
  ctx.lineTo(x1, y1);
  ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(x1, y1);
  ctx.lineTo(x1 - 10 * Math.cos(a - 0.4), y1 - 10 * Math.sin(a - 0.4));
  ctx.lineTo(x1 - 10 * Math.cos(a + 0.4), y1 - 10 * Math.sin(a + 0.4));
  ctx.closePath();
  ctx.fill();
}

function drawRobot(time) {
  const [i, a] = locate(time);
  const baseX = lerp(data.base_x, i, a);
  const cx = canvas.width * 0.45;
  const toX = (x) => cx + (x - baseX) * pxPerM;
  const toY = (z) => groundY - z * pxPerM;
  const half = canvas.width / pxPerM / 2;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  drawTerrain(toX, toY, baseX - half - 0.2, baseX + half + 0.2);

  const px = toX(baseX);
  const pz = toY(lerp(data.base_z, i, a));
  // The boom comes in from behind the picture plane: drawn as a grey bar to the pivot.
  ctx.strokeStyle = '#999';
  ctx.lineWidth = 4;
  ctx.beginPath();
  ctx.moveTo(px, pz);
  ctx.lineTo(px, 20);
  ctx.stroke();

  const stance = data.stance[i];
  const walking = data.state[i] === 2;
  // Left leg first: the right leg is drawn in front.
  for (const side of [1, 0]) {
    const leg = data.legs[SIDES[side]];
    const hip = [toX(lerp(leg.hip_x, i, a)), toY(lerp(leg.hip_z, i, a))];
    const knee = [toX(lerp(leg.knee_x, i, a)), toY(lerp(leg.knee_z, i, a))];
    const foot = [toX(lerp(leg.foot_x, i, a)), toY(lerp(leg.foot_z, i, a))];
    ctx.strokeStyle = COLORS[SIDES[side]];
    ctx.lineWidth = 6;
    ctx.lineCap = 'round';
    ctx.beginPath();
    ctx.moveTo(px, pz);
    ctx.lineTo(...hip);
    ctx.lineTo(...knee);
    ctx.lineTo(...foot);
    ctx.stroke();
    ctx.fillStyle = '#333';
    ctx.beginPath();
    ctx.arc(...knee, 4, 0, 2 * Math.PI);
    ctx.fill();
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(...foot, Math.max(footRadius * pxPerM, 3), 0, 2 * Math.PI);
    const contact = side === 0 ? data.contact_r[i] : data.contact_l[i];
    if ((walking && stance === side) || (!walking && contact)) {
      ctx.fillStyle = COLORS[SIDES[side]];
      ctx.fill();
    }
    ctx.stroke();
  }
  // Pelvis: the boom pitch axis and a short bar showing the pitch.
  const pitch = lerp(data.pitch, i, a);
  ctx.strokeStyle = '#222';
  ctx.lineWidth = 5;
  ctx.beginPath();
  ctx.moveTo(px - 0.06 * pxPerM * Math.cos(pitch), pz - 0.06 * pxPerM * Math.sin(pitch));
  ctx.lineTo(px + 0.06 * pxPerM * Math.cos(pitch), pz + 0.06 * pxPerM * Math.sin(pitch));
  ctx.stroke();
  ctx.fillStyle = '#222';
  ctx.beginPath();
  ctx.arc(px, pz, 6, 0, 2 * Math.PI);
  ctx.fill();

  const fx = lerp(data.push_x, i, a);
  const fz = lerp(data.push_z, i, a);
  const force = Math.hypot(fx, fz);
  if (force > 0.05) {
    const scale = 25; // px per newton
    arrow(px, pz, px + fx * scale, pz - fz * scale, '#d62728');
    ctx.fillStyle = '#d62728';
    ctx.font = 'bold 13px sans-serif';
    ctx.fillText(`${force.toFixed(2)} N`, px + fx * scale + 6, pz - fz * scale - 6);
  }

  ctx.fillStyle = '#222';
  ctx.font = '13px sans-serif';
  ctx.fillText(`x = ${baseX.toFixed(3)} m`, 10, 18);
}

// --- charts ---------------------------------------------------------------------------------

const charts = [];
const chartBox = document.getElementById('charts');

function addChart(title, series, opts = {}) {
  const box = document.createElement('div');
  box.className = 'chart';
  const h = document.createElement('div');
  h.className = 'chart-title';
  h.textContent = title;
  box.appendChild(h);
  chartBox.appendChild(box);
  const u = new uPlot(
    {
      width: Math.min(chartBox.clientWidth || 960, 980),
      height: opts.height || 170,
      scales: { x: { time: false } },
      axes: [{ label: 't (s)' }, { label: opts.unit || '', size: 60 }],
      series: [{ label: 't' }, ...series.map(([label, , color, extra]) =>
        ({ label, stroke: color, width: 1.5, ...(extra || {}) }))],
      legend: { live: true },
    },
    [data.t, ...series.map(([, values]) => values)],
    box,
  );
  const cursor = document.createElement('div');
  cursor.className = 'time-cursor';
  u.over.appendChild(cursor);
  u.over.addEventListener('click', () => {
    const left = u.cursor.left;
    if (left != null && left >= 0) seek(u.posToVal(left, 'x'));
  });
  charts.push({ u, cursor });
  return u;
}

addChart('forward speed (m/s)', [
  ['desired', data.v_des, '#888'],
  ['boom (actual)', data.v_act, '#2ca02c'],
], { unit: 'm/s' });
addChart('step length (m)', [
  ['commanded', data.step_cmd, '#888'],
  ['realised at touchdown', data.step_last, '#9467bd'],
], { unit: 'm' });
for (const side of SIDES) {
  addChart(`${side} leg joint angles (rad)`, [
    ['hip desired', data.q_des[`${side}_hip`], '#aaa', { dash: [5, 4] }],
    ['hip', data.q[`${side}_hip`], COLORS[side]],
    ['knee desired', data.q_des[`${side}_knee`], '#666', { dash: [5, 4] }],
    ['knee', data.q[`${side}_knee`], '#d62728'],
  ], { unit: 'rad' });
}
addChart('walking state (0 hold, 1 touchdown, 2 walking, 3 stopped, 4 fallen) and stance (0 right, 1 left)', [
  ['state', data.state, '#17becf', { paths: uPlot.paths.stepped({ align: 1 }) }],
  ['stance', data.stance, '#bcbd22', { paths: uPlot.paths.stepped({ align: 1 }) }],
], { unit: '', height: 130 });

// --- time ------------------------------------------------------------------------------------

function render() {
  const [i] = locate(view.time);
  drawRobot(view.time);
  timeLabel.textContent = `t = ${view.time.toFixed(3)} s`;
  stateLabel.textContent = `${STATE_NAMES[data.state[i]] ?? data.state[i]}, ` +
    `stance ${SIDES[data.stance[i]]}, step ${data.steps[i]}`;
  scrub.value = String(i);
  for (const { u, cursor } of charts) {
    cursor.style.left = `${u.valToPos(view.time, 'x')}px`;
  }
  document.body.dataset.time = view.time.toFixed(3);
  document.body.dataset.playing = view.playing ? 'yes' : 'no';
}

function seek(time) {
  view.time = Math.min(Math.max(time, t0), t1);
  render();
}

function setPlaying(on) {
  view.playing = on;
  view.lastWall = null;
  playButton.innerHTML = on ? '&#10074;&#10074; pause' : '&#9654; play';
  if (on && view.time >= t1) view.time = t0;
  render();
  if (on) requestAnimationFrame(tick);
}

function tick(wall) {
  if (!view.playing) return;
  if (view.lastWall !== null) {
    view.time += ((wall - view.lastWall) / 1000) * view.speed;
    if (view.time >= t1) {
      view.time = t1;
      view.playing = false;
      playButton.innerHTML = '&#9654; play';
    }
  }
  view.lastWall = wall;
  render();
  if (view.playing) requestAnimationFrame(tick);
}

playButton.addEventListener('click', () => setPlaying(!view.playing));
scrub.addEventListener('input', () => seek(data.t[Number(scrub.value)]));
speedSelect.addEventListener('change', () => { view.speed = Number(speedSelect.value); });
document.addEventListener('keydown', (e) => {
  if (e.key === ' ' && e.target.tagName !== 'INPUT' && e.target.tagName !== 'SELECT') {
    e.preventDefault();
    setPlaying(!view.playing);
  }
});

window.addEventListener('resize', () => {
  const width = Math.min(chartBox.clientWidth || 960, 980);
  for (const { u } of charts) u.setSize({ width, height: u.height });
  render();
});

render();
