// What the xr page (afterimage_video/web/xr.js) takes from three.js: tools/vendor-three
// bundles these, and only these, into afterimage_video/web/vendor/three.min.js.
export {
  Color,
  Group,
  Mesh,
  MeshBasicMaterial,
  NearestFilter,
  PerspectiveCamera,
  PlaneGeometry,
  SRGBColorSpace,
  Scene,
  Texture,
  Vector3,
  WebGLRenderer,
} from "three";
