// The reachcast viewer: people as capsules over time, the scene's obstacles, palm paths, a legend
// with a toggle per motion, play/pause and a time slider. The data comes from the page itself
// (<script id="reachcast-data">, format in docs/viewer.md); nothing is fetched.
import {
  AmbientLight,
  Box3,
  BoxGeometry,
  CapsuleGeometry,
  CatmullRomCurve3,
  Color,
  CylinderGeometry,
  DirectionalLight,
  EdgesGeometry,
  GridHelper,
  Group,
  HemisphereLight,
  LineBasicMaterial,
  LineSegments,
  Matrix4,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  Scene,
  SphereGeometry,
  TubeGeometry,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const kRecordedColour = '#1f5fbf';
const kPartnerColour = '#d9822b';
const kPredictionColours = ['#2e9e44', '#c62828', '#7b3fb5', '#00838f', '#c2185b', '#8d8d1f',
  '#6d4c41', '#e6a700', '#455a64', '#5c6bc0', '#ef6c00', '#26a69a', '#8e24aa', '#9e9d24'];
const kUp = new Vector3(0, 1, 0);
const kTrunkLinks = new Set(['pelvis', 'torso', 'head']);

const data = JSON.parse(document.getElementById('reachcast-data').textContent);
const view = document.getElementById('view');
const legend = document.getElementById('legend');
const slider = document.getElementById('slider');
const clock = document.getElementById('clock');
const playButton = document.getElementById('play');

const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(new Color('#eef0f3'));
view.appendChild(renderer.domElement);

const scene = new Scene();
const camera = new PerspectiveCamera(40, 1, 0.05, 100);
camera.up.set(0, 0, 1);  // the recordings' world frame is z-up
const controls = new OrbitControls(camera, renderer.domElement);
controls.addEventListener('change', render);

scene.add(new HemisphereLight('#ffffff', '#8a8f96', 1.6));
scene.add(new AmbientLight('#ffffff', 0.4));
const sun = new DirectionalLight('#ffffff', 1.6);
sun.position.set(2, -3, 6);
scene.add(sun);

// Obstacles of the scene, in a group the legend can hide.
const obstacles = new Group();
scene.add(obstacles);
for (const o of data.obstacles || []) obstacles.add(obstacleMesh(o));

// Bodies of the current episode; rebuilt when the episode changes.
let episodeIndex = 0;
let bodies = [];
let duration = 0;
let time = 0;
let playing = false;
let lastTick = 0;
let showPaths = true;
const episodeGroup = new Group();
scene.add(episodeGroup);
let grid = null;
let online = null;

function obstacleMesh(o) {
  let geometry;
  if (o.shape === 'box') {
    geometry = new BoxGeometry(o.size[0], o.size[1], o.size[2]);
  } else if (o.shape === 'cylinder') {
    geometry = new CylinderGeometry(o.radius, o.radius, o.length, 32).rotateX(Math.PI / 2);
  } else if (o.shape === 'capsule') {
    geometry = new CapsuleGeometry(o.radius, o.length, 8, 24).rotateX(Math.PI / 2);
  } else {
    geometry = new SphereGeometry(o.radius, 32, 16);
  }
  const table = /table/i.test(o.name);
  const mesh = new Mesh(geometry, new MeshStandardMaterial({
    color: table ? '#b89468' : '#d8cdb8', roughness: 0.85, metalness: 0,
  }));
  const r = o.rotation;
  const placement = new Matrix4().set(r[0], r[1], r[2], o.position[0], r[3], r[4], r[5],
    o.position[1], r[6], r[7], r[8], o.position[2], 0, 0, 0, 1);
  mesh.applyMatrix4(placement);
  mesh.name = o.name;
  const edges = new LineSegments(new EdgesGeometry(geometry, 30),
    new LineBasicMaterial({ color: table ? '#6b4f2c' : '#7d6e55' }));
  mesh.add(edges);
  return mesh;
}

function colourOf(body, predictionIndex) {
  if (body.role === 'recorded') return kRecordedColour;
  if (body.role === 'partner') return kPartnerColour;
  return kPredictionColours[predictionIndex % kPredictionColours.length];
}

// Last frame at or before t (frame 0 before the first time).
function frameAt(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

class BodyView {
  constructor(body, colour) {
    this.body = body;
    this.colour = colour;
    this.frames = body.time.length;
    this.numPoints = body.points.length;
    this.group = new Group();
    // Predictions are ghosts over the recording; their trunk (pelvis, torso, head) fainter than
    // their arm, so that several of them leave the recorded body readable.
    const ghost = body.role === 'predicted';
    const material = (trunk) => new MeshStandardMaterial({
      color: colour, roughness: 0.6, metalness: 0, transparent: ghost,
      opacity: ghost ? (trunk ? 0.12 : 0.5) : 1, depthWrite: !ghost,
    });
    const limbMaterial = material(false);
    const trunkMaterial = material(true);
    const a = new Vector3();
    const b = new Vector3();
    this.links = body.links.map((link) => {
      this.point(0, link.a, a);
      this.point(0, link.b, b);
      const ball = link.a === link.b;
      const length = ball ? 0 : Math.max(a.distanceTo(b), 1e-3);
      const trunk = kTrunkLinks.has(link.name);
      const mesh = new Mesh(new CapsuleGeometry(link.radius, length, 6, 20),
        trunk ? trunkMaterial : limbMaterial);
      mesh.renderOrder = ghost ? 2 : 0;
      this.group.add(mesh);
      return { link, mesh, length, ball };
    });
    // The palm path as a thin tube (WebGL lines are one pixel wide) with a dot at its end.
    this.path = null;
    if (body.path >= 0) {
      const points = [];
      for (let f = 0; f < this.frames; ++f) {
        const p = this.point(f, body.path, new Vector3());
        if (points.length === 0 || p.distanceTo(points[points.length - 1]) > 1e-3) points.push(p);
      }
      this.path = new Group();
      const pathMaterial = new MeshStandardMaterial({ color: colour, roughness: 0.5 });
      if (points.length >= 2) {
        const curve = new CatmullRomCurve3(points);
        const segments = Math.min(4 * points.length, 2000);
        this.path.add(new Mesh(new TubeGeometry(curve, segments, 0.0035, 6, false), pathMaterial));
      }
      const end = new Mesh(new SphereGeometry(0.012, 16, 8), pathMaterial);
      end.position.copy(this.point(this.frames - 1, body.path, new Vector3()));
      this.path.add(end);
    }
    this.setVisible(body.visible !== false);
  }

  point(frame, index, out) {
    const k = 3 * (frame * this.numPoints + index);
    const p = this.body.positions;
    return out.set(p[k], p[k + 1], p[k + 2]);
  }

  setVisible(visible) {
    this.visible = visible;
    this.group.visible = visible;
    if (this.path) this.path.visible = visible && showPaths;
  }

  setTime(t) {
    const f = frameAt(this.body.time, t);
    const a = new Vector3();
    const b = new Vector3();
    const axis = new Vector3();
    for (const l of this.links) {
      this.point(f, l.link.a, a);
      this.point(f, l.link.b, b);
      l.mesh.position.copy(a).add(b).multiplyScalar(0.5);
      axis.copy(b).sub(a);
      const length = axis.length();
      if (l.ball || length < 1e-9) {
        l.mesh.quaternion.identity();
        l.mesh.scale.set(1, 1, 1);
      } else {
        l.mesh.quaternion.setFromUnitVectors(kUp, axis.divideScalar(length));
        l.mesh.scale.set(1, length / l.length, 1);
      }
    }
    return f;
  }

  dispose() {
    for (const l of this.links) l.mesh.geometry.dispose();
    if (this.path) this.path.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
  }
}

// Online prediction over the episode (the updates of `reachcast stream`): a ball per candidate
// goal, larger and more opaque the more likely it is (the most likely one dark), that goal's
// predicted remainder as a tube from the palm, and the posterior as bars in the legend. Each
// shows the last update at or before the slider's time.
const kOnlineColour = '#1b1f24';  // apart from the predictions' palette
const kGoalColour = '#9aa3ad';

class OnlineView {
  constructor(updates) {
    this.updates = updates;
    this.times = updates.map((u) => u.time);
    this.index = -2;
    this.visible = true;
    this.group = new Group();
    this.goals = new Map();
    for (const u of updates) {
      for (const g of u.goals) {
        if (this.goals.has(g.name)) continue;
        // Drawn over everything: a goal behind a box or an arm stays in sight.
        const mesh = new Mesh(new SphereGeometry(1, 24, 12), new MeshStandardMaterial({
          color: kGoalColour, roughness: 0.5, transparent: true, opacity: 0.5, depthWrite: false,
          depthTest: false,
        }));
        mesh.position.set(g.position[0], g.position[1], g.position[2]);
        mesh.renderOrder = 3;
        this.group.add(mesh);
        this.goals.set(g.name, mesh);
      }
    }
    this.pathMaterial = new MeshStandardMaterial({ color: kOnlineColour, roughness: 0.5 });
    this.path = null;
    this.panel = document.createElement('div');
    this.panel.className = 'online';
  }

  current() {
    return this.index >= 0 ? this.updates[this.index] : null;
  }

  setVisible(visible) {
    this.visible = visible;
    this.group.visible = visible;
  }

  setTime(t) {
    const index = this.times.length > 0 && this.times[0] <= t ? frameAt(this.times, t) : -1;
    if (index === this.index) return;
    this.index = index;
    const u = this.current();
    const best = u && u.most_likely >= 0 ? u.goals[u.most_likely].name : null;
    for (const [name, mesh] of this.goals) {
      const g = u ? u.goals.find((x) => x.name === name) : null;
      const p = g ? g.probability : 0;
      const r = 0.012 + 0.04 * Math.sqrt(p);
      mesh.scale.set(r, r, r);
      mesh.material.opacity = 0.3 + 0.6 * p;
      mesh.material.color.set(name === best ? kOnlineColour : kGoalColour);
    }
    if (this.path) {
      this.group.remove(this.path);
      this.path.geometry.dispose();
      this.path = null;
    }
    const palm = u ? u.remainder.palm : [];
    if (palm.length >= 6) {
      const points = [];
      for (let i = 0; i < palm.length; i += 3) {
        const p = new Vector3(palm[i], palm[i + 1], palm[i + 2]);
        if (points.length === 0 || p.distanceTo(points[points.length - 1]) > 1e-4) points.push(p);
      }
      if (points.length >= 2) {
        const curve = new CatmullRomCurve3(points);
        this.path = new Mesh(new TubeGeometry(curve, 4 * points.length, 0.006, 8, false),
          this.pathMaterial);
        this.group.add(this.path);
      }
    }
    this.drawPanel(u, best);
  }

  drawPanel(u, best) {
    this.panel.textContent = '';
    const head = document.createElement('div');
    head.className = 'online-head';
    head.textContent = u ? `update at ${u.time.toFixed(2)} s: ${best || 'no goal'}`
      : 'no update yet';
    this.panel.appendChild(head);
    for (const name of this.goals.keys()) {
      const g = u ? u.goals.find((x) => x.name === name) : null;
      const p = g ? g.probability : 0;
      const row = document.createElement('div');
      row.className = 'online-goal';
      row.dataset.goal = name;
      const label = document.createElement('span');
      label.textContent = name;
      const bar = document.createElement('span');
      bar.className = 'bar';
      const fill = document.createElement('span');
      fill.style.width = `${(100 * p).toFixed(1)}%`;
      fill.style.background = name === best ? kOnlineColour : kGoalColour;
      bar.appendChild(fill);
      const value = document.createElement('span');
      value.className = 'value';
      value.textContent = p.toFixed(2);
      row.append(label, bar, value);
      this.panel.appendChild(row);
    }
  }

  dispose() {
    for (const mesh of this.goals.values()) mesh.geometry.dispose();
    if (this.path) this.path.geometry.dispose();
  }
}

function pointIndex(body, name) {
  return body.points.indexOf(name);
}

// Frames the scene and the episode's bodies from the side of the active person's reaching arm,
// so that both people, the table and the palm paths are in view.
function frameCamera() {
  const box = new Box3();
  if (obstacles.visible) box.expandByObject(obstacles);
  const p = new Vector3();
  for (const v of bodies) {
    for (let f = 0; f < v.frames; ++f) {
      for (let i = 0; i < v.numPoints; ++i) box.expandByPoint(v.point(f, i, p));
    }
  }
  if (box.isEmpty()) box.set(new Vector3(-1, -1, 0), new Vector3(1, 1, 2));
  const centre = box.getCenter(new Vector3());
  const radius = Math.max(box.getSize(new Vector3()).length() / 2, 0.3);

  const active = bodies.find((v) => v.body.role === 'recorded') || bodies[0];
  const partner = bodies.find((v) => v.body.role === 'partner');
  let across = new Vector3(1, 0, 0);
  let side = new Vector3(0, -1, 0);
  if (active) {
    const root = active.point(0, 0, new Vector3());
    const other = partner ? partner.point(0, 0, new Vector3())
      : (active.body.path >= 0 ? active.point(active.frames - 1, active.body.path, new Vector3())
        : centre.clone());
    across = other.sub(root).setZ(0);
    if (across.length() < 1e-6) across.set(1, 0, 0);
    across.normalize();
    side = new Vector3(-across.y, across.x, 0);
    const torso = pointIndex(active.body, 'torso');
    const shoulder = pointIndex(active.body, 'shoulder');
    if (torso >= 0 && shoulder >= 0) {
      const right = active.point(0, shoulder, new Vector3()).sub(active.point(0, torso, new Vector3()));
      if (right.dot(side) < 0) side.negate();
    }
  }
  const elevation = (38 * Math.PI) / 180;
  const direction = side.multiplyScalar(Math.cos(elevation)).add(new Vector3(0, 0, Math.sin(elevation)));
  // Distance at which the obstacles' corners and the bodies' points fill at most 80 % of the
  // view (a few secant steps from the distance of the bounding sphere).
  const corners = [];
  for (const o of obstacles.visible ? obstacles.children : []) {
    o.updateMatrixWorld();
    const vertices = o.geometry.getAttribute('position');
    for (let i = 0; i < vertices.count; ++i) {
      corners.push(new Vector3().fromBufferAttribute(vertices, i).applyMatrix4(o.matrixWorld));
    }
  }
  for (const v of bodies) {
    const stride = Math.max(1, Math.floor(v.frames / 40));
    for (let f = 0; f < v.frames; f += stride) {
      for (let i = 0; i < v.numPoints; ++i) corners.push(v.point(f, i, new Vector3()));
    }
  }
  // Fitted into the part of the view right of the legend (resize() centres it there).
  const free = freeWidth();
  camera.clearViewOffset();
  camera.aspect = free / Math.max(view.clientHeight, 1);
  camera.updateProjectionMatrix();
  let distance = radius / Math.sin(((camera.fov / 2) * Math.PI) / 180);
  for (let iteration = 0; iteration < 6; ++iteration) {
    camera.position.copy(centre).addScaledVector(direction, distance);
    camera.lookAt(centre);
    camera.updateMatrixWorld();
    let extent = 0;
    for (const c of corners) {
      const ndc = c.clone().project(camera);
      extent = Math.max(extent, Math.abs(ndc.x), Math.abs(ndc.y));
    }
    distance *= 0.5 + 0.5 * (extent / 0.8);
  }
  camera.position.copy(centre).addScaledVector(direction, distance);
  controls.target.copy(centre);
  camera.near = distance / 50;
  camera.far = distance * 10;
  resize();
  controls.update();

  if (grid) scene.remove(grid);
  const floor = Math.min(0, box.min.z);
  const size = Math.ceil(2.5 * radius * 2) / 2 + 1;
  grid = new GridHelper(size * 2, Math.round(size * 8), '#b9bec6', '#d9dce1');
  grid.rotation.x = Math.PI / 2;
  grid.position.set(centre.x, centre.y, floor);
  scene.add(grid);
}

function buildLegend() {
  legend.textContent = '';
  const title = document.createElement('h1');
  title.textContent = data.title || 'reachcast viewer';
  legend.appendChild(title);
  if (data.episodes.length > 1) {
    const select = document.createElement('select');
    data.episodes.forEach((e, i) => {
      const option = document.createElement('option');
      option.value = String(i);
      option.textContent = e.name;
      select.appendChild(option);
    });
    select.value = String(episodeIndex);
    select.addEventListener('change', () => showEpisode(Number(select.value)));
    legend.appendChild(select);
  } else if (data.episodes[0].name !== title.textContent) {
    const name = document.createElement('div');
    name.className = 'episode';
    name.textContent = data.episodes[0].name;
    legend.appendChild(name);
  }
  const roles = { recorded: 'recorded', partner: 'partner', predicted: 'prediction' };
  for (const v of bodies) {
    const role = roles[v.body.role] || v.body.role;
    legend.appendChild(toggle(v.body.label, role === v.body.label ? '' : role, v.colour,
      v.body.role === 'predicted', v.visible, (on) => v.setVisible(on)));
  }
  if (online) {
    const section = document.createElement('div');
    section.className = 'group';
    section.appendChild(toggle('online prediction', '', kOnlineColour, false, online.visible,
      (on) => online.setVisible(on)));
    section.appendChild(online.panel);
    legend.appendChild(section);
  }
  const group = document.createElement('div');
  group.className = 'group';
  group.appendChild(toggle('palm paths', '', null, false, showPaths, (on) => {
    showPaths = on;
    for (const v of bodies) v.setVisible(v.visible);
  }));
  if ((data.obstacles || []).length > 0) {
    group.appendChild(toggle('table and boxes', '', '#b89468', false, obstacles.visible,
      (on) => { obstacles.visible = on; }));
  }
  legend.appendChild(group);
  const hint = document.createElement('div');
  hint.className = 'hint';
  hint.textContent = 'drag: rotate · right-drag: pan · wheel: zoom · space: play/pause';
  legend.appendChild(hint);
}

function toggle(label, role, colour, ghost, checked, onChange) {
  const row = document.createElement('label');
  const box = document.createElement('input');
  box.type = 'checkbox';
  box.checked = checked;
  box.dataset.label = label;
  box.addEventListener('change', () => { onChange(box.checked); render(); });
  row.appendChild(box);
  if (colour) {
    const swatch = document.createElement('span');
    swatch.className = ghost ? 'swatch ghost' : 'swatch';
    swatch.style.background = colour;
    row.appendChild(swatch);
  }
  const text = document.createElement('span');
  text.textContent = label;
  row.appendChild(text);
  if (role) {
    const r = document.createElement('span');
    r.className = 'role';
    r.textContent = `(${role})`;
    row.appendChild(r);
  }
  return row;
}

function showEpisode(index) {
  episodeIndex = index;
  for (const v of bodies) v.dispose();
  if (online) online.dispose();
  episodeGroup.clear();
  const updates = data.episodes[index].online || [];
  online = updates.length > 0 ? new OnlineView(updates) : null;
  if (online) episodeGroup.add(online.group);
  // Predictions shown at first get the first colours of the palette, the hidden ones the rest.
  const episodeBodies = data.episodes[index].bodies;
  const predicted = episodeBodies.filter((b) => b.role === 'predicted');
  const order = [...predicted.filter((b) => b.visible !== false),
    ...predicted.filter((b) => b.visible === false)];
  bodies = episodeBodies.map((body) => {
    const v = new BodyView(body, colourOf(body, order.indexOf(body)));
    episodeGroup.add(v.group);
    if (v.path) episodeGroup.add(v.path);
    return v;
  });
  duration = 0;
  for (const v of bodies) duration = Math.max(duration, v.body.time[v.frames - 1]);
  if (online) duration = Math.max(duration, online.times[online.times.length - 1]);
  slider.max = String(duration);
  buildLegend();
  resize();
  frameCamera();
  setTime(0);
}

function setTime(t) {
  time = Math.min(Math.max(t, 0), duration);
  slider.value = String(time);
  const recorded = bodies.find((v) => v.body.role === 'recorded') || bodies[0];
  let frame = 0;
  for (const v of bodies) {
    const f = v.setTime(time);
    if (v === recorded) frame = f;
  }
  if (online) online.setTime(time);
  clock.textContent = `${time.toFixed(2)} / ${duration.toFixed(2)} s · frame ${frame + 1}/${recorded ? recorded.frames : 0}`;
  render();
}

function render() {
  renderer.render(scene, camera);
}

// Width of the view right of the legend, or the whole width when the legend takes most of it.
function freeWidth() {
  const width = Math.max(view.clientWidth, 1);
  const covered = legend.offsetWidth + 20;
  return covered < 0.45 * width ? width - covered : width;
}

function resize() {
  const width = Math.max(view.clientWidth, 1);
  const height = Math.max(view.clientHeight, 1);
  renderer.setSize(width, height, false);
  camera.aspect = width / height;
  // Shifts the picture right by half the legend, so what was framed sits beside it.
  camera.setViewOffset(width, height, -(width - freeWidth()) / 2, 0, width, height);
  camera.updateProjectionMatrix();
}

function setPlaying(on) {
  playing = on;
  playButton.textContent = on ? 'Pause' : 'Play';
  if (on) {
    if (time >= duration) setTime(0);
    lastTick = performance.now();
    requestAnimationFrame(tick);
  }
}

function tick(now) {
  if (!playing) return;
  const step = Math.max(0, (now - lastTick) / 1000);
  lastTick = now;
  setTime(time + step);
  if (time >= duration) setPlaying(false); else requestAnimationFrame(tick);
}

slider.addEventListener('input', () => {
  if (playing) setPlaying(false);
  setTime(Number(slider.value));
});
playButton.addEventListener('click', () => setPlaying(!playing));
window.addEventListener('keydown', (event) => {
  if (event.code === 'Space' && event.target.tagName !== 'INPUT') {
    event.preventDefault();
    setPlaying(!playing);
  }
});
window.addEventListener('resize', () => { resize(); render(); });

showEpisode(0);

// For scripts and tests: the data the page holds and its state.
window.reachcastViewer = {
  data,
  episode: () => episodeIndex,
  showEpisode,
  bodies: () => bodies.map((v) => ({ label: v.body.label, role: v.body.role, frames: v.frames, visible: v.visible })),
  duration: () => duration,
  time: () => time,
  setTime,
  playing: () => playing,
  // The online update shown (null without online updates; update -1 before the first).
  online: () => {
    if (!online) return null;
    const u = online.current();
    const probabilities = {};
    if (u) for (const g of u.goals) probabilities[g.name] = g.probability;
    return {
      updates: online.updates.length,
      update: online.index,
      time: u ? u.time : null,
      mostLikely: u && u.most_likely >= 0 ? u.goals[u.most_likely].name : null,
      probabilities,
      visible: online.visible,
    };
  },
};
