// tools/viewer/viewer.js: plays a bsc-export .glb (a face mesh whose
// blendshapes are morph targets, animated by one LINEAR weights channel)
// with its audio.  The audio element is the clock: every frame the
// animation mixer is set to audio.currentTime, so picture and sound cannot
// drift apart, and seeking the audio (scrub bar, a click on the curves)
// moves the face.  Without audio a wall clock plays the animation alone.
//
// Files come from the two file inputs, or from the query string:
//   index.html?glb=URL&audio=URL[&curves=jawOpen,mouthClose,...][&t=seconds]
// (URLs relative to the page).  For tests, window.lipkitViewer exposes
// ready (a promise), seek(t), time(), state and the renderer.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const DEFAULT_CURVES = ['jawOpen', 'mouthClose', 'mouthFunnel', 'mouthPucker', 'mouthSmileLeft'];
const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf'];

const $ = (id) => document.getElementById(id);
const faceCanvas = $('face');
const curvesCanvas = $('curves');
const audio = $('audio');
const playButton = $('play');
const scrub = $('scrub');
const clockLabel = $('clock');
const statusLine = $('status');

const params = new URLSearchParams(window.location.search);
const wantedCurves = params.has('curves') ?
  params.get('curves').split(',').filter((s) => s.length > 0) : DEFAULT_CURVES;

// --- renderer, scene, camera ----------------------------------------------
const renderer = new THREE.WebGLRenderer({ canvas: faceCanvas, antialias: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(faceCanvas.clientWidth || 480, faceCanvas.clientHeight || 480, false);
// glTF vertex colours (COLOR_0) and factors are linear; three works in
// linear sRGB and converts to sRGB on output (its default colour management,
// said here so that nobody turns it off and washes the face out).
THREE.ColorManagement.enabled = true;
renderer.outputColorSpace = THREE.SRGBColorSpace;
renderer.toneMapping = THREE.NoToneMapping;

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xd8dde3);
const camera = new THREE.PerspectiveCamera(25, 1, 0.001, 100);
scene.add(camera);
scene.add(new THREE.HemisphereLight(0xffffff, 0x60605a, 1.4));
const keyLight = new THREE.DirectionalLight(0xffffff, 2.2);
keyLight.position.set(0.4, 0.5, 1.0);
camera.add(keyLight);  // the light follows the camera when the face is orbited
const controls = new OrbitControls(camera, faceCanvas);
controls.enableDamping = false;

const state = {
  root: null, mesh: null, mixer: null, action: null, clip: null,
  duration: 0, curves: null, playing: false,
  wallStart: 0, wallOffset: 0,   // the clock without audio
  audioReady: false,
};

function setStatus(text, isError) {
  statusLine.textContent = text;
  statusLine.className = isError ? 'error' : '';
}

// --- the clock --------------------------------------------------------------
function hasAudio() { return state.audioReady; }

function time() {
  if (hasAudio()) return audio.currentTime;
  if (state.playing) return state.wallOffset + (performance.now() - state.wallStart) / 1000;
  return state.wallOffset;
}

function updateDuration() {
  const clipDur = state.clip ? state.clip.duration : 0;
  const audioDur = hasAudio() && isFinite(audio.duration) ? audio.duration : 0;
  state.duration = Math.max(clipDur, audioDur);
  scrub.max = String(state.duration);
  scrub.disabled = state.duration <= 0;
  playButton.disabled = state.duration <= 0;
  drawCurvesBackground();
  invalidate();
}

// Sets the animation to time t and renders the face, the curves' playhead
// and the transport.
function renderAt(t) {
  if (state.mixer) {
    // Hold the last key after the clip's end (the audio may be longer)
    // instead of looping back to the start.
    const end = state.clip.duration;
    state.mixer.setTime(Math.max(0, end > 0 ? Math.min(t, end * (1 - 1e-9)) : 0));
  }
  controls.update();
  renderer.render(scene, camera);
  drawPlayhead(t);
  if (!scrubbing) scrub.value = String(t);  // not under the user's pointer
  const fps = 60;
  clockLabel.textContent = t.toFixed(3) + ' / ' + state.duration.toFixed(3) + ' s, frame ' +
    Math.round(t * fps);
}

// Draws a frame only while playing or after something changed (a seek, a
// load, an orbit of the camera): WebGL on a CPU (SwiftShader, the tests'
// headless chromium) would otherwise spend a core redrawing a still face.
let dirty = true;
let scrubbing = false;
function invalidate() { dirty = true; }
controls.addEventListener('change', invalidate);

function tick() {
  requestAnimationFrame(tick);
  if (!state.playing && !dirty) return;
  dirty = false;
  let t = time();
  if (state.playing && !hasAudio() && t >= state.duration) {
    state.playing = false;
    state.wallOffset = state.duration;
    t = state.duration;
    playButton.textContent = 'Play';
  }
  renderAt(t);
}

async function play() {
  if (state.duration <= 0) return;
  if (time() >= state.duration - 1e-3) await seek(0);
  if (hasAudio()) {
    await audio.play();
  } else {
    state.wallStart = performance.now();
  }
  state.playing = true;
  playButton.textContent = 'Pause';
}

function pause() {
  if (hasAudio()) audio.pause();
  else state.wallOffset = time();
  state.playing = false;
  invalidate();
  playButton.textContent = 'Play';
}

// Moves the clock to t seconds; resolves once the audio has seeked and the
// face is drawn at the audio's new time (returned).
function seek(t) {
  t = Math.max(0, Math.min(Number(t), state.duration || 0));
  if (!hasAudio()) {
    state.wallOffset = t;
    state.wallStart = performance.now();
    renderAt(t);
    return Promise.resolve(t);
  }
  return new Promise((resolve) => {
    const done = () => { renderAt(audio.currentTime); resolve(audio.currentTime); };
    if (Math.abs(audio.currentTime - t) < 1e-6 && !audio.seeking) { done(); return; }
    audio.addEventListener('seeked', done, { once: true });
    audio.currentTime = t;
  });
}

// --- curves under the face ------------------------------------------------
const curvesBackground = document.createElement('canvas');
const PAD = { left: 34, right: 8, top: 8, bottom: 34 };

function sizeCurvesCanvas() {
  const dpr = window.devicePixelRatio || 1;
  const w = curvesCanvas.clientWidth || 480;
  const h = curvesCanvas.clientHeight || 170;
  for (const c of [curvesCanvas, curvesBackground]) {
    c.width = Math.round(w * dpr);
    c.height = Math.round(h * dpr);
  }
  return { w, h, dpr };
}

function xOf(t, w) {
  const d = state.duration > 0 ? state.duration : 1;
  return PAD.left + (w - PAD.left - PAD.right) * t / d;
}

function drawCurvesBackground() {
  const { w, h, dpr } = sizeCurvesCanvas();
  const g = curvesBackground.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  const plotH = h - PAD.top - PAD.bottom;
  const yOf = (v) => PAD.top + plotH * (1 - Math.max(0, Math.min(1, v)));
  g.strokeStyle = '#ccc';
  g.lineWidth = 1;
  g.font = '10px sans-serif';
  g.fillStyle = '#555';
  for (const v of [0, 0.5, 1]) {
    g.beginPath(); g.moveTo(PAD.left, yOf(v)); g.lineTo(w - PAD.right, yOf(v)); g.stroke();
    g.fillText(v.toFixed(1), 4, yOf(v) + 3);
  }
  if (state.duration > 0) {
    const step = state.duration > 5 ? 1 : 0.5;
    for (let s = 0; s <= state.duration + 1e-9; s += step) {
      g.fillText(s.toFixed(1), xOf(s, w) - 6, PAD.top + plotH + 11);
    }
  }
  const c = state.curves;
  if (!c) return;
  const n = c.times.length;
  let legendX = PAD.left;
  c.shown.forEach((name, k) => {
    const j = c.index[name];
    g.strokeStyle = COLOURS[k % COLOURS.length];
    g.lineWidth = 1.5;
    g.beginPath();
    for (let i = 0; i < n; i++) {
      const x = xOf(c.times[i], w), y = yOf(c.values[i * c.stride + j]);
      if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
    }
    g.stroke();
    g.fillStyle = COLOURS[k % COLOURS.length];
    g.fillRect(legendX, h - 12, 10, 3);
    g.fillText(name, legendX + 13, h - 8);
    legendX += 18 + g.measureText(name).width + 8;
  });
  if (c.missing.length > 0) {
    g.fillStyle = '#b00';
    g.fillText('not in the model: ' + c.missing.join(', '), PAD.left, PAD.top + 10);
  }
}

function drawPlayhead(t) {
  const dpr = window.devicePixelRatio || 1;
  const w = curvesCanvas.width / dpr, h = curvesCanvas.height / dpr;
  const g = curvesCanvas.getContext('2d');
  g.setTransform(1, 0, 0, 1, 0, 0);
  g.clearRect(0, 0, curvesCanvas.width, curvesCanvas.height);
  g.drawImage(curvesBackground, 0, 0);
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  if (state.duration <= 0) return;
  const x = xOf(Math.min(t, state.duration), w);
  g.strokeStyle = '#000';
  g.lineWidth = 1;
  g.beginPath(); g.moveTo(x, PAD.top); g.lineTo(x, h - PAD.bottom); g.stroke();
}

function timeAtCurvesX(clientX) {
  const r = curvesCanvas.getBoundingClientRect();
  const frac = (clientX - r.left - PAD.left) / (r.width - PAD.left - PAD.right);
  return Math.max(0, Math.min(1, frac)) * state.duration;
}

// --- loading ----------------------------------------------------------------
function frameCamera(object) {
  const box = new THREE.Box3().setFromObject(object);
  const size = box.getSize(new THREE.Vector3());
  const centre = box.getCenter(new THREE.Vector3());
  // The face's height and width fill about 90% of the (square) view.
  const radius = Math.max(size.x, size.y) / 2 || 0.1;
  const dist = radius / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.1;
  camera.position.set(centre.x, centre.y, centre.z + dist + size.z / 2);
  camera.near = dist / 100;
  camera.far = dist * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

async function loadGlb(source, label) {
  const loader = new GLTFLoader();
  const gltf = typeof source === 'string' ?
    await loader.loadAsync(source) : await loader.parseAsync(source, '');
  if (state.root) scene.remove(state.root);
  state.root = gltf.scene;
  scene.add(gltf.scene);
  state.mesh = null;
  gltf.scene.traverse((o) => { if (!state.mesh && o.isMesh && o.morphTargetDictionary) state.mesh = o; });
  if (!state.mesh) throw new Error(label + ': no mesh with morph targets');
  if (gltf.animations.length === 0) throw new Error(label + ': no animation');
  state.clip = gltf.animations[0];
  state.mixer = new THREE.AnimationMixer(gltf.scene);
  state.action = state.mixer.clipAction(state.clip);
  state.action.play();
  const track = state.clip.tracks.find((tr) => tr.name.endsWith('.morphTargetInfluences'));
  if (!track) throw new Error(label + ': the animation has no weights channel');
  const dict = state.mesh.morphTargetDictionary;
  state.curves = {
    times: track.times, values: track.values,
    stride: track.values.length / track.times.length,
    index: dict,
    shown: wantedCurves.filter((n) => n in dict),
    missing: wantedCurves.filter((n) => !(n in dict)),
  };
  frameCamera(gltf.scene);
  updateDuration();
  return {
    targets: Object.keys(dict).length, keys: track.times.length,
    clipDuration: state.clip.duration,
  };
}

// python3 -m http.server answers no Range requests, and without them
// chromium cannot seek a media element (currentTime snaps back to 0): a URL
// is fetched whole and played from a blob: URL, which seeks anywhere.
async function loadAudioUrl(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error('cannot load audio ' + url + ': HTTP ' + r.status);
  return loadAudio(URL.createObjectURL(await r.blob()), url);
}

function loadAudio(src, label) {
  return new Promise((resolve, reject) => {
    state.audioReady = false;
    const ok = () => { cleanup(); state.audioReady = true; updateDuration(); resolve(audio.duration); };
    const bad = () => { cleanup(); updateDuration(); reject(new Error('cannot load audio ' + (label || src))); };
    const cleanup = () => {
      audio.removeEventListener('loadedmetadata', ok);
      audio.removeEventListener('error', bad);
    };
    audio.addEventListener('loadedmetadata', ok);
    audio.addEventListener('error', bad);
    audio.src = src;
    audio.load();
  });
}

audio.addEventListener('ended', () => { state.playing = false; playButton.textContent = 'Play'; invalidate(); });
audio.addEventListener('pause', () => { if (hasAudio()) { state.playing = false; playButton.textContent = 'Play'; invalidate(); } });
audio.addEventListener('seeked', invalidate);

playButton.addEventListener('click', () => { (state.playing ? Promise.resolve(pause()) : play()).catch(report); });
scrub.addEventListener('input', () => { seek(Number(scrub.value)).catch(report); });
let dragging = false;
curvesCanvas.addEventListener('pointerdown', (e) => { dragging = true; seek(timeAtCurvesX(e.clientX)).catch(report); });
curvesCanvas.addEventListener('pointermove', (e) => { if (dragging) seek(timeAtCurvesX(e.clientX)).catch(report); });
scrub.addEventListener('pointerdown', () => { scrubbing = true; });
window.addEventListener('pointerup', () => { dragging = false; scrubbing = false; });
window.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target.tagName !== 'INPUT') { e.preventDefault(); playButton.click(); }
});

function report(err) {
  const message = String(err && err.message ? err.message : err);
  setStatus(message, true);
  console.error('lipkit viewer: ' + message);
}

$('glb-file').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  if (!f) return;
  try {
    pause();
    const info = await loadGlb(await f.arrayBuffer(), f.name);
    setStatus(f.name + ': ' + info.targets + ' morph targets, ' + info.keys + ' keys, ' +
      info.clipDuration.toFixed(3) + ' s');
    await seek(0);
  } catch (err) { report(err); }
});
$('audio-file').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  if (!f) return;
  try {
    pause();
    await loadAudio(URL.createObjectURL(f), f.name);
    await seek(0);
  } catch (err) { report(err); }
});

// The query string's files; window.lipkitViewer.ready settles when they are in.
async function loadFromQuery() {
  const glb = params.get('glb'), au = params.get('audio');
  const parts = [];
  if (glb) {
    const info = await loadGlb(glb, glb);
    parts.push(glb + ': ' + info.targets + ' morph targets, ' + info.keys + ' keys, ' +
      info.clipDuration.toFixed(3) + ' s');
  }
  if (au) {
    const d = await loadAudioUrl(au);
    parts.push(au + ': ' + d.toFixed(3) + ' s');
  }
  if (parts.length > 0) setStatus(parts.join('; '));
  if (params.has('t')) await seek(Number(params.get('t')));
  return { glb, audio: au, duration: state.duration };
}

drawCurvesBackground();
requestAnimationFrame(tick);
const ready = loadFromQuery();
ready.catch(report);

window.lipkitViewer = { ready, seek, time, play, pause, state, renderer, audio };
