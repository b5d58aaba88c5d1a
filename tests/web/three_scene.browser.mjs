// In Chromium, for tests/web/test_scene_in_three.py: three.js's GLTFLoader loads the GLB the
// test hands over (window.sceneGlb, base64: a scene of `render -o scene.glb`) and draws it from the viewer's place, the origin looking
// down -Z, on a canvas of the image's size with a field of view that the quad fills exactly,
// so that each texel lands on one pixel: once for each of ?seconds=S,S,... Which quad shows at
// S is what an engine without KHR_node_visibility (three.js has none) reads from the root
// node's extras; at 0 the extension's own `visible` flags are used. window.result:
// {drawn: [{seconds, pixels (RGBA, bottom row first, base64), shown}], width, height,
// material, extras} or {error}.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";

/** The image the segments show at `seconds`: the last one started by then. */
function shownAt(segments, seconds) {
  return segments.filter((segment) => segment.start_seconds <= seconds).at(-1);
}

function base64(bytes) {
  let text = "";
  for (let i = 0; i < bytes.length; i += 0x8000) {
    text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  }
  return btoa(text);
}

async function draw() {
  const times = (new URLSearchParams(location.search).get("seconds") || "0").split(",");
  const glb = Uint8Array.from(atob(window.sceneGlb), (c) => c.charCodeAt(0));
  const gltf = await new GLTFLoader().parseAsync(glb.buffer, "");
  const root = gltf.scene.getObjectByName("afterimage");
  const extras = root.userData;
  const [width, height] = extras.size;
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  document.body.appendChild(renderer.domElement);
  const fov = THREE.MathUtils.radToDeg(2 * Math.atan(extras.quad_m[1] / 2 / extras.distance_m));
  const camera = new THREE.PerspectiveCamera(fov, width / height, 0.01, 1000);
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  const gl = renderer.getContext();
  const drawn = times.map(Number).map((seconds) => {
    for (const quad of root.children) {
      const flag = quad.userData.gltfExtensions.KHR_node_visibility.visible;
      quad.visible = seconds === 0 ? flag : quad.name === shownAt(extras.segments, seconds).image;
    }
    renderer.render(scene, camera);
    const pixels = new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    const shown = root.children.filter((quad) => quad.visible).map((quad) => quad.name);
    return { seconds, pixels: base64(pixels), shown };
  });
  const material = root.children[0].material.type;
  return { drawn, width, height, material, extras };
}

draw().then(
  (result) => {
    window.result = result;
  },
  (error) => {
    window.result = { error: `${error}\n${error.stack}` };
  },
);
