// The qsplan viewer: draws QS_DATA (tools/qsplan/viewer_data.hpp) with three.js r111.
// QS_DATA holds every pose already; this script only places meshes, so it does no kinematics.
//   shapes[b]          body b of the model: {kind: box|sphere|capsule, half | radius, half_length}
//   obstacles[i]       a shape with its world pose
//   robot_bodies       the full robot: body_begin, body_end, start, goal, poses (per state)
//   levels[k]          a quotient level of the path's sequence, same fields, at projected states
//   states, waypoints  how many animation states; the state index of each path waypoint
//   length[s]          metric distance from the start along the path at state s
//   trees[k]           a level's search tree (a trees file, tools/common/trees_json.hpp): name, space,
//                      full (the whole robot's), nodes, positions (x y z per kept node),
//                      parents (-1 for the root)
//   frame              [lo, hi], the content box the camera frames (tools/qsplan/content_box.hpp)
// A pose is 12 numbers (x y z, then the rotation row by row); a pose list holds, per state, the
// level's bodies in order. URL hash, read at load and on every change: #t=F shows the fraction F
// in [0, 1] of the path, paused; #play=0 pauses, #play=1 plays.
(function () {
  'use strict';
  const D = QS_DATA;
  const planar = D.world === 'plane';
  THREE.Object3D.DefaultUp.set(0, 0, 1);  // the .qs world is z-up

  const view = document.getElementById('qs-view');
  const status = document.getElementById('qs-status');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(view.clientWidth, view.clientHeight);
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f5f7);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8890a0, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(0.4, -0.6, 1);
  scene.add(sun);

  // Planar shapes lie at z = 0; a disk is drawn as a flat cylinder of this height.
  const extent = new THREE.Vector3().fromArray(D.bounds[1]).sub(new THREE.Vector3().fromArray(D.bounds[0]));
  const diskHeight = 0.02 * Math.max(extent.x, extent.y);

  function material(color, opacity) {
    const m = new THREE.MeshLambertMaterial({ color: color });
    if (opacity < 1) { m.transparent = true; m.opacity = opacity; m.depthWrite = false; }
    return m;
  }

  // One shape in its own frame (capsule axis along local x, as engine/core/model.hpp says).
  function shapeObject(s, mat) {
    if (s.kind === 'box') {
      return new THREE.Mesh(new THREE.BoxGeometry(2 * s.half[0], 2 * s.half[1], 2 * s.half[2]), mat);
    }
    if (s.kind === 'sphere') {
      if (!planar) return new THREE.Mesh(new THREE.SphereGeometry(s.radius, 24, 16), mat);
      const disk = new THREE.Mesh(new THREE.CylinderGeometry(s.radius, s.radius, diskHeight, 32), mat);
      disk.rotation.x = Math.PI / 2;  // three's cylinder axis is y; a disk's is z
      return disk;
    }
    const group = new THREE.Group();
    if (s.radius === 0) {  // a plain segment
      const g = new THREE.Geometry();
      g.vertices.push(new THREE.Vector3(-s.half_length, 0, 0), new THREE.Vector3(s.half_length, 0, 0));
      group.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: mat.color })));
      return group;
    }
    const tube = new THREE.Mesh(new THREE.CylinderGeometry(s.radius, s.radius, 2 * s.half_length, 24), mat);
    tube.rotation.z = Math.PI / 2;  // y axis onto x
    group.add(tube);
    for (const end of [-1, 1]) {
      const cap = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 20, 12), mat);
      cap.position.x = end * s.half_length;
      group.add(cap);
    }
    return group;
  }

  // An object whose world matrix is set from a pose (12 numbers at `at` of `poses`).
  function placed(object) {
    const holder = new THREE.Group();
    holder.matrixAutoUpdate = false;
    holder.add(object);
    return holder;
  }
  function place(holder, poses, at) {
    const p = poses;
    holder.matrix.set(p[at + 3], p[at + 4], p[at + 5], p[at],
                      p[at + 6], p[at + 7], p[at + 8], p[at + 1],
                      p[at + 9], p[at + 10], p[at + 11], p[at + 2],
                      0, 0, 0, 1);
    holder.matrixWorldNeedsUpdate = true;
  }

  // The bodies of a level as one group, placed at state `index` of `poses`.
  class Robot {
    constructor(level, color, opacity) {
      this.level = level;
      this.count = level.body_end - level.body_begin;
      this.group = new THREE.Group();
      this.holders = [];
      const mat = material(color, opacity);
      for (let b = level.body_begin; b < level.body_end; ++b) {
        const h = placed(shapeObject(D.shapes[b], mat));
        this.holders.push(h);
        this.group.add(h);
      }
      scene.add(this.group);
    }
    show(poses, index) {
      for (let i = 0; i < this.count; ++i) place(this.holders[i], poses, 12 * (index * this.count + i));
    }
  }

  const content = new THREE.Group();  // obstacles, ghosts and the trace
  scene.add(content);
  const obstacles = new THREE.Group();  // what may hide the robot from the camera (resetView)
  content.add(obstacles);
  for (const o of D.obstacles) {
    const h = placed(shapeObject(o, material(0x8c8c8c, 1)));
    place(h, o.pose, 0);
    obstacles.add(h);
  }

  // The world's bounds, a light wireframe (a rectangle at z = 0 in the plane).
  {
    const lo = D.bounds[0], hi = D.bounds[1];
    const g = new THREE.Geometry();
    const zs = planar ? [0] : [lo[2], hi[2]];
    const corner = (i, z) => new THREE.Vector3(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], z);
    const ring = [0, 1, 3, 2, 0];
    for (const z of zs) for (let k = 0; k < 4; ++k) g.vertices.push(corner(ring[k], z), corner(ring[k + 1], z));
    if (!planar) for (let i = 0; i < 4; ++i) g.vertices.push(corner(i, lo[2]), corner(i, hi[2]));
    scene.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0xb8c0d0 })));
  }

  const full = D.robot_bodies;
  const ghosts = new THREE.Group();
  const startGhost = new Robot(full, 0x20a040, 0.3), goalGhost = new Robot(full, 0xd03030, 0.3);
  startGhost.show(full.start, 0);
  goalGhost.show(full.goal, 0);
  ghosts.add(startGhost.group, goalGhost.group);
  content.add(ghosts);

  const robot = new Robot(full, 0x3070d0, 1);
  const hasPath = D.states > 0;
  robot.show(hasPath ? full.poses : full.start, 0);

  // The swept path of the last body's origin, read from the poses.
  const trace = new THREE.Group();
  if (hasPath) {
    const g = new THREE.Geometry(), n = robot.count;
    for (let s = 0; s < D.states; ++s) g.vertices.push(new THREE.Vector3().fromArray(full.poses, 12 * (s * n + n - 1)));
    trace.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x1040a0 })));
    content.add(trace);
  }

  // One toggle per quotient level of the path's sequence, its robot at the projected states.
  const levelColors = [0xe08020, 0x9040c0, 0x20a0a0, 0xc04080, 0x808020];
  function toggle(into, id, text, object) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.id = id;
    box.checked = object.visible;
    box.addEventListener('change', function () { object.visible = box.checked; draw(); });
    label.append(box, ' ' + text);
    document.getElementById(into).append(label);
  }
  const levelRobots = D.levels.map(function (level, k) {
    const r = new Robot(level, levelColors[k % levelColors.length], 0.55);
    r.group.visible = false;
    toggle('qs-levels', 'qs-level-' + k, level.name + ' (' + level.space + ')', r.group);
    return r;
  });

  // The planner's trees as line segments, node to parent, one colour per level (the paper's
  // figure 3): quotient levels' trees (first in a trees file) in their robots' colours, the full
  // robot's in the next one, as the SVG draws them (render_svg.cpp).
  // Shown at first; one toggle each.
  const quotientTrees = D.trees.filter(function (t) { return !t.full; }).length;
  D.trees.forEach(function (tree, k) {
    const color = levelColors[(tree.full ? quotientTrees : k) % levelColors.length];
    const p = tree.positions, edges = new Float32Array(6 * Math.max(0, tree.parents.length - 1));
    let at = 0;
    for (let i = 1; i < tree.parents.length; ++i) {
      const j = tree.parents[i];
      edges.set([p[3 * i], p[3 * i + 1], p[3 * i + 2], p[3 * j], p[3 * j + 1], p[3 * j + 2]], at);
      at += 6;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(edges, 3));
    const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: color, transparent: true, opacity: 0.7 }));
    scene.add(lines);
    toggle('qs-trees', 'qs-tree-' + k, 'tree ' + tree.name + ' (' + tree.parents.length + ' nodes)', lines);
  });

  document.getElementById('qs-title').textContent = D.robot + ': ' + D.space +
    (hasPath ? ', path of ' + D.waypoints.length + ' waypoints' : ', no path');

  // Camera and orbit controls, framed on the content box: the robot's swept bodies and the parts
  // of obstacles near them, never the world's bounds (tools/qsplan/content_box.hpp says the rule).
  const camera = new THREE.PerspectiveCamera(40, view.clientWidth / view.clientHeight, 0.01, 1000);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', draw);
  function contentBox() {
    return new THREE.Box3(new THREE.Vector3().fromArray(D.frame[0]), new THREE.Vector3().fromArray(D.frame[1]));
  }
  // Spatial worlds: the camera looks from above (35 degrees) at the azimuth, among eight, from
  // which obstacles hide the fewest of the robot's body origins along the path (at start and goal
  // without one): a ray from the camera to each must not meet an obstacle first. Ties go to the
  // first candidate (from -x, +y), so a scene with nothing in the way keeps one default view.
  // Planar worlds: from straight above (a hair south, so that +y stays up on the screen).
  function viewDirection(center, distance) {
    if (planar) return new THREE.Vector3(0, -1e-3, 1);
    const points = [], n = robot.count, p = hasPath ? full.poses : full.start.concat(full.goal);
    const poses = p.length / (12 * n), every = Math.max(1, Math.floor(poses / 40));
    for (let s = 0; s < poses; s += every)
      for (let i = 0; i < n; ++i) points.push(new THREE.Vector3().fromArray(p, 12 * (s * n + i)));
    scene.updateMatrixWorld(true);
    const ray = new THREE.Raycaster(), eye = new THREE.Vector3(), towards = new THREE.Vector3();
    let best = null, bestSeen = -1;
    for (let k = 0; k < 8; ++k) {
      const azimuth = Math.PI * (0.75 + k / 4), elevation = 35 * Math.PI / 180;
      const dir = new THREE.Vector3(Math.cos(azimuth) * Math.cos(elevation), Math.sin(azimuth) * Math.cos(elevation),
                                    Math.sin(elevation));
      eye.copy(center).addScaledVector(dir, distance);
      let seen = 0;
      for (const q of points) {
        const far = towards.copy(q).sub(eye).length();
        ray.set(eye, towards.normalize());
        ray.far = far;
        if (!ray.intersectObject(obstacles, true).some(function (h) { return h.object.isMesh && h.distance < far - 1e-6; })) ++seen;
      }
      if (seen > bestSeen) { best = dir; bestSeen = seen; }
    }
    return best;
  }
  let direction = null;  // chosen once: "reset view" returns to it
  function resetView() {
    const sphere = contentBox().getBoundingSphere(new THREE.Sphere());
    const distance = 1.15 * sphere.radius / Math.sin((camera.fov * Math.PI / 180) / 2) + 1e-6;
    if (!direction) direction = viewDirection(sphere.center, distance);
    camera.position.copy(sphere.center).addScaledVector(direction, distance);
    camera.near = distance / 100;
    camera.far = distance * 100;
    camera.updateProjectionMatrix();
    controls.target.copy(sphere.center);
    controls.update();
  }
  resetView();

  // Playback: a position along the path by metric length, advanced on a timer (a timer rather than
  // requestAnimationFrame, which headless browsers under a virtual time budget barely call).
  const total = hasPath ? D.length[D.states - 1] : 0;
  const secondsPerPath = 8;  // at 1x
  let along = 0, playing = hasPath, index = 0;
  function applyHash() {
    const params = new URLSearchParams(location.hash.slice(1));
    if (params.has('play')) playing = hasPath && params.get('play') !== '0';
    if (params.has('t')) { along = total * Math.min(1, Math.max(0, Number(params.get('t')) || 0)); playing = false; }
  }
  applyHash();

  function stateAt(s) {  // the last state at or before metric length s
    let lo = 0, hi = D.states - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (D.length[mid] <= s + 1e-12) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function goalError() {  // largest distance between a displayed body and its goal pose
    let worst = 0;
    const a = new THREE.Vector3(), b = new THREE.Vector3();
    robot.holders.forEach(function (h, i) {
      worst = Math.max(worst, a.setFromMatrixPosition(h.matrix).distanceTo(b.setFromMatrixPosition(goalGhost.holders[i].matrix)));
    });
    return worst;
  }
  const scrub = document.getElementById('qs-scrub'), playButton = document.getElementById('qs-play');
  function show() {
    if (hasPath) {
      index = stateAt(along);
      robot.show(full.poses, index);
      for (const r of levelRobots) r.show(r.level.poses, index);
      scrub.value = String(total > 0 ? Math.round(1000 * along / total) : 0);
      const w = D.waypoints.filter(function (s) { return s <= index; }).length;
      document.getElementById('qs-where').textContent = 'waypoint ' + w + '/' + D.waypoints.length +
        ', state ' + (index + 1) + '/' + D.states;
    }
    playButton.textContent = playing ? 'pause' : 'play';
    draw();
    if (status.dataset.state !== 'error') {
      status.dataset.state = 'ok';
      status.dataset.index = String(index);
      status.dataset.states = String(D.states);
      status.dataset.goalError = goalError().toExponential(3);
      status.textContent = '';
    }
  }
  function draw() { renderer.render(scene, camera); }

  let last = performance.now();
  setInterval(function () {
    const now = performance.now(), dt = (now - last) / 1000;
    last = now;
    if (!playing || total <= 0) return;
    along += dt * Number(document.getElementById('qs-speed').value) * total / secondsPerPath;
    if (along > total) along = 0;  // loop
    show();
  }, 40);

  playButton.addEventListener('click', function () { playing = !playing && hasPath; show(); });
  scrub.addEventListener('input', function () { along = total * Number(scrub.value) / 1000; playing = false; show(); });
  function stepWaypoint(direction) {
    playing = false;
    const targets = direction > 0 ? D.waypoints.filter(function (s) { return s > index; })
                                  : D.waypoints.filter(function (s) { return s < index; });
    if (targets.length) along = D.length[direction > 0 ? targets[0] : targets[targets.length - 1]];
    show();
  }
  document.getElementById('qs-prev').addEventListener('click', function () { stepWaypoint(-1); });
  document.getElementById('qs-next').addEventListener('click', function () { stepWaypoint(1); });
  document.getElementById('qs-reset').addEventListener('click', function () { resetView(); draw(); });
  document.getElementById('qs-trace').addEventListener('change', function (e) { trace.visible = e.target.checked; draw(); });
  document.getElementById('qs-ghosts').addEventListener('change', function (e) { ghosts.visible = e.target.checked; draw(); });
  document.addEventListener('keydown', function (e) {
    if (e.key === ' ') { playing = !playing && hasPath; show(); e.preventDefault(); }
  });
  window.addEventListener('hashchange', function () { applyHash(); show(); });
  window.addEventListener('resize', function () {
    camera.aspect = view.clientWidth / view.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(view.clientWidth, view.clientHeight);
    draw();
  });
  show();
})();
