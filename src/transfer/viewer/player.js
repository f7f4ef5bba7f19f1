// The page of `smplsynth export --format glb --viewer` (docs/render.md, "Watching the
// animation"): plays NAME.glb, whose bytes NAME.glb.js (loaded before this file) pushes onto
// window.smplsynthGlb as base64, since a page opened from the file system may load scripts but not
// fetch files. On three.js r111's plain scripts: GLTFLoader parses the bytes, an AnimationMixer
// loops the file's one animation (keyframe k at k/30 s), OrbitControls turns the camera. Skinning
// and the morph targets (the pose correctives, one per keyframe) need a material made for them.
(function () {
  'use strict';

  var delivered = (window.smplsynthGlb || [])[0];
  var canvas = document.getElementById('player-canvas');
  var button = document.getElementById('player-play');
  var label = document.getElementById('player-keyframe');

  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false,
                                           preserveDrawingBuffer: true });  // for reading pixels
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf7f7f7);
  var camera = new THREE.PerspectiveCamera(30, 1, 0.05, 50);
  var light = new THREE.DirectionalLight(0xffffff, 0.6);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.65), light);
  var controls = new THREE.OrbitControls(camera, canvas);
  var clock = new THREE.Clock();
  var mixer = null, action = null, times = [], playing = true, dirty = true;
  controls.addEventListener('change', function () { dirty = true; });

  function bytes(base64) {
    var text = atob(base64), out = new Uint8Array(text.length);
    for (var i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
    return out.buffer;
  }

  // Lambert, the file's vertex colours (--color) where it has them, skinned, and morphed where
  // the file has the correctives (three r111 blends the 8 largest weights, and at most two are
  // non-zero between two keyframes).
  function material(mesh) {
    var geometry = mesh.geometry;
    return new THREE.MeshLambertMaterial({
      color: geometry.attributes.color ? 0xffffff : 0x9db4d9,
      vertexColors: geometry.attributes.color ? THREE.VertexColors : THREE.NoColors,
      skinning: Boolean(mesh.isSkinnedMesh),
      morphTargets: Boolean(geometry.morphAttributes.position),
      side: THREE.DoubleSide });
  }

  // The camera in front of the body's bind pose, framing its height.
  function frame(object) {
    var box = new THREE.Box3().setFromObject(object), centre = new THREE.Vector3();
    var size = new THREE.Vector3();
    box.getCenter(centre);
    box.getSize(size);
    var distance = 1.3 * Math.max(size.x, size.y) / (2 * Math.tan(THREE.Math.degToRad(15)));
    controls.target.copy(centre);
    camera.position.set(centre.x, centre.y, centre.z + distance);
    controls.update();
  }

  function loaded(gltf) {
    gltf.scene.traverse(function (node) {
      if (!node.isMesh) return;
      node.material = material(node);
      node.frustumCulled = false;  // the bounding box is the bind pose's, not the animated one's
    });
    scene.add(gltf.scene);
    frame(gltf.scene);
    var clip = gltf.animations[0];
    if (clip && clip.duration > 0) {
      mixer = new THREE.AnimationMixer(gltf.scene);
      action = mixer.clipAction(clip);
      action.play();  // loops (THREE.LoopRepeat)
      times = clip.tracks[0].times;
    } else {
      playing = false;
      button.disabled = true;
    }
    resize();
    document.documentElement.dataset.playerReady = '1';
    requestAnimationFrame(tick);
  }

  // The keyframe last passed, 0 to B − 1.
  function keyframe() {
    if (!action) return 0;
    var k = 0;
    while (k + 1 < times.length && times[k + 1] <= action.time + 1e-6) ++k;
    return k;
  }

  function tick() {
    var delta = clock.getDelta();
    if (playing && mixer) {
      mixer.update(delta);
      dirty = true;
    }
    if (dirty) {
      light.position.copy(camera.position);
      renderer.render(scene, camera);
      label.textContent = 'keyframe ' + keyframe() + ' of ' + Math.max(times.length, 1) +
                          ' (0 to ' + (Math.max(times.length, 1) - 1) + ')';
      dirty = false;
    }
    requestAnimationFrame(tick);
  }

  function resize() {
    var width = canvas.clientWidth, height = canvas.clientHeight;
    renderer.setSize(width, height, false);
    camera.aspect = width / Math.max(height, 1);
    camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener('resize', resize);

  button.addEventListener('click', function () {
    playing = !playing;
    button.textContent = playing ? 'pause' : 'play';
    clock.getDelta();  // the time paused does not count
  });

  if (!delivered) {
    console.error('player: no .glb script (NAME.glb.js) was loaded');
    return;
  }
  new THREE.GLTFLoader().parse(bytes(delivered.glb), '', loaded, function (error) {
    console.error('player: ' + delivered.file + ': ' + error);
  });
})();
