// Renders one glTF model the way Tessera's scene_* benchmark scenes do and
// POSTs the frame times and the last frame to the page's own server.
// Query: model (URL), aa (1: antialias, 0: none), warmup, frames, seconds,
// token (echoed back so the server knows which run answered).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';

const WIDTH = 1920, HEIGHT = 1080, VFOV_DEG = 45;
const params = new URLSearchParams(location.search);
const token = params.get('token') || '';

async function report(body) {
  await fetch('/result', {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ token, ...body }),
  });
}

function median(values) {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

// The framing camera: the bounds' sphere fills the narrower field of view.
function frameCamera(object) {
  const box = new THREE.Box3().setFromObject(object);
  const c = box.getCenter(new THREE.Vector3());
  const r = box.getSize(new THREE.Vector3()).length() / 2;
  const aspect = WIDTH / HEIGHT;
  const vfov = THREE.MathUtils.degToRad(VFOV_DEG);
  const hfov = 2 * Math.atan(Math.tan(vfov / 2) * aspect);
  const d = r / Math.sin(Math.min(vfov, hfov) / 2);
  const camera = new THREE.PerspectiveCamera(VFOV_DEG, aspect, Math.max(d - 1.5 * r, d * 0.002), d + 1.5 * r);
  camera.position.set(c.x, c.y, c.z + d);
  camera.lookAt(c);
  camera.updateMatrixWorld();
  return { camera, center: c.toArray(), radius: r, distance: d };
}

async function run() {
  const antialias = params.get('aa') === '1';
  const warmup = Number(params.get('warmup') || 2);
  const minFrames = Number(params.get('frames') || 10);
  const minMs = 1000 * Number(params.get('seconds') || 1);

  const canvas = document.getElementById('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias, preserveDrawingBuffer: true });
  const gl = renderer.getContext();
  const info = {
    three: THREE.REVISION,
    webgl2: typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext,
    version: gl.getParameter(gl.VERSION),
    renderer: gl.getParameter(gl.RENDERER),
    vendor: gl.getParameter(gl.VENDOR),
  };
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  if (debug) {
    info.renderer = gl.getParameter(debug.UNMASKED_RENDERER_WEBGL);
    info.vendor = gl.getParameter(debug.UNMASKED_VENDOR_WEBGL);
  }
  info.samples = gl.getParameter(gl.SAMPLES);
  info.max_samples = gl.getParameter(gl.MAX_SAMPLES);
  info.device_pixel_ratio = window.devicePixelRatio;

  renderer.setPixelRatio(1);
  renderer.setSize(WIDTH, HEIGHT, false);
  renderer.toneMapping = THREE.ACESFilmicToneMapping;
  renderer.outputColorSpace = THREE.SRGBColorSpace;

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x808080);
  const pmrem = new THREE.PMREMGenerator(renderer);
  scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
  pmrem.dispose();

  const gltf = await new GLTFLoader().loadAsync(params.get('model'));
  scene.add(gltf.scene);  // rest pose: no mixer, no animation
  const framing = frameCamera(gltf.scene);
  info.camera = { center: framing.center, radius: framing.radius, distance: framing.distance,
                  near: framing.camera.near, far: framing.camera.far };

  // A 1-pixel read waits for the frame and, with antialias, for its resolve.
  const pixel = new Uint8Array(4);
  const frame = () => {
    const t0 = performance.now();
    renderer.render(scene, framing.camera);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    return performance.now() - t0;
  };

  const warm = [];
  for (let i = 0; i < warmup; ++i) warm.push(frame());
  const times = [];
  const start = performance.now();
  while (times.length < minFrames || performance.now() - start < minMs) times.push(frame());

  info.first_ms = warm.length ? warm[0] : times[0];
  info.warmup_ms = warm;
  info.frame_ms = times;
  info.ms_per_frame = median(times);
  info.triangles = renderer.info.render.triangles;
  info.draw_calls = renderer.info.render.calls;
  info.png = canvas.toDataURL('image/png');
  await report({ ok: true, ...info });
}

run().catch((e) => report({ ok: false, error: String(e && e.stack || e) }));
