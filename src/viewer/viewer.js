// The report viewer: the scene (scene.js, the GLB as base64) in three.js, the report
// (report.js) beside it. Everything is local: the page opens from a copied folder with
// no server and no network. Plain script, not a module: Chromium refuses module scripts
// on file:// pages.
(function () {
  'use strict';
  const T = window.THREE;
  const report = window.SCANWALK_REPORT || { evaluations: [], storeys: [] };
  const $ = (id) => document.getElementById(id);
  // JSON has no infinity: an open bound of the lowest or highest storey is null.
  report.storeys = (report.storeys || []).map((s) => ({
    lo: s.lo === null ? -Infinity : s.lo, hi: s.hi === null ? Infinity : s.hi }));
  const state = { ready: false, error: null, current: 0, playing: false, follow: false,
                  time: 0, duration: 0, frames: 0, selected: null, flights: 0 };
  window.scanwalkViewer = { state, report };

  function fail(message) {
    state.error = String(message);
    $('error').textContent = 'The scene could not be shown: ' + message;
    $('loading').textContent = '';
    console.error('scanwalk viewer: ' + message);
  }
  if (!T || !T.GLTFLoader) { fail('three.js is missing (vendor/three/three-bundle.min.js)'); return; }
  if (!window.SCANWALK_SCENE) { fail('scene.js is missing'); return; }

  const view = $('view');
  const renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setSize(view.clientWidth || 800, view.clientHeight || 600);
  renderer.setClearColor(0xeceef2, 1);
  renderer.domElement.tabIndex = 0;
  renderer.domElement.setAttribute('aria-label', '3D view: drag to turn, wheel to zoom');
  view.appendChild(renderer.domElement);

  const scene = new T.Scene();
  const camera = new T.PerspectiveCamera(50, (view.clientWidth || 800) / (view.clientHeight || 600), 0.05, 2000);
  camera.position.set(10, 10, 10);
  scene.add(new T.HemisphereLight(0xffffff, 0x8a8a80, 2.2));
  const sun = new T.DirectionalLight(0xffffff, 1.8);
  sun.position.set(5, 12, 8);
  scene.add(sun);
  const controls = new T.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = true;
  // No OrbitControls keys: the arrows step the walk (see the keydown handler).
  const clock = new T.Clock();
  const cut = new T.Plane(new T.Vector3(0, -1, 0), Infinity);
  renderer.clippingPlanes = [];

  let gltf = null, mixer = null, action = null, flight = null, bounds = null;
  const groups = [];

  function base64ToBytes(b64) {
    const bin = atob(b64);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out.buffer;
  }

  function fmt(v, unit, digits) {
    return v === null || v === undefined ? '–' : Number(v).toFixed(digits) + ' ' + unit;
  }

  function evaluation(i) { return report.evaluations[i] || null; }
  function node(name) { return gltf ? gltf.scene.getObjectByName(name) : null; }
  function worldOf(obj) { const v = new T.Vector3(); obj.getWorldPosition(v); return v; }

  function fitAll() {
    if (!bounds) return;
    const c = bounds.getCenter(new T.Vector3());
    const size = bounds.getSize(new T.Vector3()).length();
    flyTo(c, new T.Vector3(c.x + size * 0.45, c.y + size * 0.55, c.z + size * 0.45));
  }

  // A short flight of the camera and its target (ease in and out).
  function flyTo(target, position) {
    const from = { p: camera.position.clone(), t: controls.target.clone() };
    if (!position) {
      const dir = camera.position.clone().sub(controls.target);
      if (dir.lengthSq() < 1e-6) dir.set(1, 1, 1);
      dir.normalize().multiplyScalar(4.5);
      if (dir.y < 1.5) dir.y = 2.5;
      position = target.clone().add(dir);
    }
    flight = { from, to: { p: position.clone(), t: target.clone() }, start: performance.now(), ms: 700 };
  }

  function setTime(t) {
    state.time = Math.max(0, Math.min(t, state.duration));
    if (action) { action.time = state.time; mixer.update(0); }
    $('time').value = state.time;
    $('clock').textContent = state.time.toFixed(1) + ' s / ' + state.duration.toFixed(1) + ' s';
  }

  function setPlaying(on) {
    state.playing = !!on && !!action;
    $('play').textContent = state.playing ? 'Pause' : 'Play';
    $('play').setAttribute('aria-label', state.playing ? 'Pause the walk' : 'Play the walk');
  }

  function selectProfile(i) {
    if (!evaluation(i)) return;
    state.current = i;
    $('profile').value = String(i);
    groups.forEach((g, k) => { if (g) g.visible = k === i; });
    const e = evaluation(i);
    if (mixer) mixer.stopAllAction();
    action = null;
    const clip = gltf.animations.find((a) => a.name === 'evaluation-' + i + '-walk');
    if (clip) {
      action = mixer.clipAction(clip);
      action.play();
      state.duration = clip.duration;
      const track = clip.tracks[0];
      state.frames = track ? track.times.length : 0;
    } else {
      state.duration = 0;
      state.frames = 0;
    }
    $('time').max = state.duration;
    $('time').disabled = !action;
    $('play').disabled = !action;
    setPlaying(false);
    setTime(0);
    const status = $('status');
    if (e.reachable) {
      status.className = '';
      status.textContent = e.profile + ': the goal is reached.' + (action ? '' : ' (This profile does not walk: its route is shown.)');
    } else {
      status.className = 'blocked';
      status.textContent = e.profile + ': not reachable. ' + (e.reason || '');
    }
    $('summary').textContent = [
      e.steps != null ? e.steps + ' steps' : 'no steps',
      'way ' + fmt(e.path_length_m, 'm', 1),
      'walk ' + fmt(e.walk_time_s, 's', 1),
      'narrowest ' + fmt(e.min_clear_width_m, 'm', 2),
      e.violations + ' violations, ' + e.warnings + ' warnings' + (e.cannot_tell ? ', ' + e.cannot_tell + ' cannot tell at this scan quality' : ''),
    ].join(' · ');
    listFindings(i);
  }

  function listFindings(i) {
    const list = $('findings');
    list.textContent = '';
    const e = evaluation(i);
    const order = e.findings.map((f, j) => j);
    const rank = { violation: 0, cannot_tell: 1, warning: 2, info: 3 };
    const r = (f) => (f.severity in rank ? rank[f.severity] : 4);
    order.sort((a, b) => r(e.findings[a]) - r(e.findings[b]) || a - b);
    order.forEach((j, n) => {
      const f = e.findings[j];
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.finding = String(j);
      b.setAttribute('aria-pressed', 'false');
      const [x, y, z] = f.location;
      b.setAttribute('aria-label', f.severity + ' ' + (n + 1) + ': ' + f.message + '. Show it in the view.');
      b.innerHTML = '<span class="num"></span><span class="sev"></span> <span class="msg"></span>';
      b.querySelector('.num').textContent = (n + 1) + '.';
      b.querySelector('.sev').textContent = f.severity === 'cannot_tell' ? 'cannot tell' : f.severity;
      b.querySelector('.sev').classList.add(f.severity);
      b.querySelector('.msg').textContent = f.message + (f.uncertainty != null && !/±/.test(f.message) ? ' (± ' + (2 * f.uncertainty).toPrecision(2) + ' ' + f.unit + ', 2u)' : '') + ' (' + x.toFixed(1) + ', ' + y.toFixed(1) + ', ' + z.toFixed(1) + ')';
      b.addEventListener('click', () => showFinding(j));
      li.appendChild(b);
      list.appendChild(li);
    });
    if (!order.length) list.innerHTML = '<li>No findings.</li>';
  }

  function showFinding(j) {
    const pin = node('evaluation-' + state.current + '-finding-' + j);
    document.querySelectorAll('#findings button').forEach((b) =>
      b.setAttribute('aria-pressed', String(b.dataset.finding === String(j))));
    if (state.selected) state.selected.scale.setScalar(1);
    if (!pin) return;
    state.selected = pin;
    pin.scale.setScalar(1.8);
    state.follow = false;
    $('follow').setAttribute('aria-pressed', 'false');
    // Show the storey the finding is on.
    const z = evaluation(state.current).findings[j].location[2];
    const k = report.storeys.findIndex((s) => z >= s.lo && z < s.hi);
    if (k >= 0 && $('storey').value !== 'all' && Number($('storey').value) < k) setStorey(String(k));
    state.flights++;
    flyTo(worldOf(pin));
  }

  function setStorey(value) {
    $('storey').value = value;
    if (value === 'all') { renderer.clippingPlanes = []; return; }
    const s = report.storeys[Number(value)];
    // Z up inside is Y up in the view: hide everything above the storey's band.
    cut.constant = Number.isFinite(s.hi) ? s.hi : 1e9;
    renderer.clippingPlanes = [cut];
  }

  // The points above head height (ceilings, high walls) hide the walk from above.
  function setCeilings(value) {
    $('ceilings').value = value;
    const other = node('environment-other');
    if (!other) return;
    other.visible = value !== 'hidden';
    other.traverse((o) => {
      if (!o.isPoints) return;
      o.material.transparent = value === 'faded';
      o.material.opacity = value === 'faded' ? 0.18 : 1;
      o.material.depthWrite = value !== 'faded';
      o.material.needsUpdate = true;
    });
  }

  function fillControls() {
    const sel = $('profile');
    report.evaluations.forEach((e, i) => {
      const o = document.createElement('option');
      o.value = String(i);
      o.textContent = e.profile + (e.reachable ? '' : ' (not reachable)');
      sel.appendChild(o);
    });
    sel.addEventListener('change', () => selectProfile(Number(sel.value)));
    const st = $('storey');
    const all = document.createElement('option');
    all.value = 'all';
    all.textContent = 'All storeys';
    st.appendChild(all);
    report.storeys.forEach((s, k) => {
      const o = document.createElement('option');
      o.value = String(k);
      o.textContent = 'Storey ' + k + ' and below';
      st.appendChild(o);
    });
    st.addEventListener('change', () => setStorey(st.value));
    $('ceilings').addEventListener('change', () => setCeilings($('ceilings').value));
    $('play').addEventListener('click', () => setPlaying(!state.playing));
    $('time').addEventListener('input', () => { setPlaying(false); setTime(Number($('time').value)); });
    $('fit').addEventListener('click', () => { state.follow = false; fitAll(); });
    $('follow').addEventListener('click', () => {
      state.follow = !state.follow;
      $('follow').setAttribute('aria-pressed', String(state.follow));
      const pelvis = node('evaluation-' + state.current + '-human-pelvis');
      if (state.follow && pelvis) {
        const p = worldOf(pelvis);
        flyTo(p, p.clone().add(new T.Vector3(-3.5, 3.2, 3.5)));
      }
    });
    $('where').textContent = report.title || '';
  }

  document.addEventListener('keydown', (ev) => {
    const tag = (ev.target && ev.target.tagName) || '';
    if (tag === 'SELECT' || tag === 'INPUT' && ev.target.type !== 'range') return;
    if (ev.key === ' ' && tag !== 'BUTTON') { ev.preventDefault(); setPlaying(!state.playing); }
    else if (ev.key === 'ArrowRight' && tag !== 'INPUT') { setTime(state.time + 1); }
    else if (ev.key === 'ArrowLeft' && tag !== 'INPUT') { setTime(state.time - 1); }
    else if (ev.key === 'Home') { setTime(0); }
    else if (ev.key === 'f' || ev.key === 'F') { state.follow = false; fitAll(); }
    else if (ev.key === 'c' || ev.key === 'C') { $('follow').click(); }
    else if (ev.key === 'h' || ev.key === 'H') {
      const order = ['faded', 'hidden', 'shown'];
      setCeilings(order[(order.indexOf($('ceilings').value) + 1) % order.length]);
    }
    else if (ev.key === 'PageUp' || ev.key === 'PageDown') {
      ev.preventDefault();
      const n = report.storeys.length;
      const cur = $('storey').value === 'all' ? n : Number($('storey').value);
      const next = Math.max(0, Math.min(n, cur + (ev.key === 'PageUp' ? 1 : -1)));
      setStorey(next >= n ? 'all' : String(next));
    } else if (/^[1-9]$/.test(ev.key) && evaluation(Number(ev.key) - 1)) { selectProfile(Number(ev.key) - 1); }
  });

  window.addEventListener('resize', () => {
    const w = view.clientWidth || 800, h = view.clientHeight || 600;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  });

  function frame() {
    const dt = Math.min(clock.getDelta(), 0.25);
    if (state.playing && action) {
      let t = state.time + dt;
      if (t > state.duration) t = 0;
      setTime(t);
    }
    if (flight) {
      const u = Math.min(1, (performance.now() - flight.start) / flight.ms);
      const s = u * u * (3 - 2 * u);
      camera.position.lerpVectors(flight.from.p, flight.to.p, s);
      controls.target.lerpVectors(flight.from.t, flight.to.t, s);
      if (u >= 1) flight = null;
    } else if (state.follow) {
      const pelvis = node('evaluation-' + state.current + '-human-pelvis');
      if (pelvis) {
        const p = worldOf(pelvis);
        camera.position.add(p.clone().sub(controls.target));
        controls.target.copy(p);
      }
    }
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }

  // For tests: pixels of the canvas that differ from the background, of those sampled.
  window.scanwalkViewer.paintedFraction = function () {
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let painted = 0, n = 0;
    for (let i = 0; i < px.length; i += 4 * 97) {
      n++;
      if (Math.abs(px[i] - 0xec) + Math.abs(px[i + 1] - 0xee) + Math.abs(px[i + 2] - 0xf2) > 24) painted++;
    }
    return n ? painted / n : 0;
  };
  window.scanwalkViewer.pelvis = function () {
    const p = node('evaluation-' + state.current + '-human-pelvis');
    return p ? worldOf(p).toArray() : null;
  };
  window.scanwalkViewer.camera = function () {
    return { position: camera.position.toArray(), target: controls.target.toArray() };
  };
  window.scanwalkViewer.markerOf = function (i, j) {
    const p = node('evaluation-' + i + '-finding-' + j);
    return p ? worldOf(p).toArray() : null;
  };
  window.scanwalkViewer.selectProfile = (i) => selectProfile(i);
  window.scanwalkViewer.setTime = (t) => setTime(t);
  window.scanwalkViewer.setPlaying = (on) => setPlaying(on);
  window.scanwalkViewer.inFlight = () => flight !== null;

  fillControls();
  new T.GLTFLoader().parse(base64ToBytes(window.SCANWALK_SCENE), '', (loaded) => {
    gltf = loaded;
    scene.add(gltf.scene);
    gltf.scene.updateMatrixWorld(true);
    mixer = new T.AnimationMixer(gltf.scene);
    const env = node('environment');
    gltf.scene.traverse((o) => {
      if (o.isPoints) { o.material.size = 0.06; o.material.sizeAttenuation = true; o.material.needsUpdate = true; }
    });
    bounds = new T.Box3().setFromObject(env || gltf.scene);
    if (bounds.isEmpty()) bounds = new T.Box3().setFromObject(gltf.scene);
    report.evaluations.forEach((e, i) => { groups[i] = node('evaluation-' + i); });
    const c = bounds.getCenter(new T.Vector3());
    const size = bounds.getSize(new T.Vector3()).length() || 10;
    camera.position.set(c.x + size * 0.45, c.y + size * 0.55, c.z + size * 0.45);
    controls.target.copy(c);
    camera.far = size * 10;
    camera.updateProjectionMatrix();
    setCeilings('faded');
    const first = report.evaluations.findIndex((e) => e.walked);
    selectProfile(first >= 0 ? first : 0);
    $('loading').textContent = '';
    state.ready = true;
    document.body.dataset.ready = 'true';
    requestAnimationFrame(frame);
  }, (err) => fail(err && err.message ? err.message : err));
})();
