// The 3D viewer of `smplsynth check --report`'s index.html (docs/transfer.md, "The 3D viewer").
// It runs on three.js r111's plain scripts (three.min.js, GLTFLoader.js, OrbitControls.js beside
// it), with no build step and no module loader, because a page opened from the file system may
// load scripts but not fetch files: each entry's meshes arrive as a script of base64 glTF binary
// (viewer/meshes/*.js) that pushes them onto window.smplsynthMeshes, which may run before this
// file (the page loads its first entry's script beside three.js, to be interactive sooner). The
// page's #viewer-data holds the entries (check_page.cpp writes it): per entry its panels (one
// view each), its mesh files and its legend.
//
// One renderer draws every view into its own part of one canvas with one camera, so turning any
// view turns them all. Meshes are centred on their bounding boxes, as PMD centres them. Every
// mesh is drawn by one shader program (Lambert, vertex colours times the material's colour), as
// compiling programs is most of the first frame's time in a software renderer.
(function () {
  'use strict';

  var data = JSON.parse(document.getElementById('viewer-data').textContent);
  var canvas = document.getElementById('viewer-canvas');
  var select = document.getElementById('viewer-entry');
  var wireframe = document.getElementById('viewer-wireframe');
  var overlay = document.getElementById('viewer-overlay');
  var background = new THREE.Color(0xf7f7f7);

  // Without multisampling: in a software renderer (no GPU, as in CI) it doubled the first frame's
  // time, and the page is to be interactive within 2 s (docs/transfer.md).
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false,
                                           preserveDrawingBuffer: true });  // for reading pixels
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setScissorTest(true);
  var camera = new THREE.PerspectiveCamera(30, 1, 0.05, 50);
  camera.position.set(0, 0.1, 4.8);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.addEventListener('change', draw);

  var loaded = {};     // entry index → { key: THREE.BufferGeometry }, once decoded
  var requested = {};  // entry index → true once its script is in the page
  var views = [];      // the shown entry's views: { scene, light, meshes: [], overlay }
  var shown = -1;

  // An entry's script's meshes ({ script, meshes: { key: base64 } }): decodes the glTF binaries
  // and shows the entry if it is the one selected.
  function add(delivered) {
    var index = data.entries.findIndex(function (e) { return e.script === delivered.script; });
    var keys = Object.keys(delivered.meshes), geometries = {}, left = keys.length;
    requested[index] = true;
    keys.forEach(function (key) {
      new THREE.GLTFLoader().parse(bytes(delivered.meshes[key]), '', function (gltf) {
        gltf.scene.traverse(function (node) { if (node.isMesh) geometries[key] = prepared(node.geometry); });
        if (--left === 0) {
          loaded[index] = geometries;
          if (Number(select.value) === index) show(index);
        }
      }, function (error) { console.error('viewer: ' + delivered.script + ': ' + error); });
    });
  }
  var early = window.smplsynthMeshes || [];
  window.smplsynthMeshes = { push: add };

  function bytes(base64) {
    var text = atob(base64), out = new Uint8Array(text.length);
    for (var i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
    return out.buffer;
  }

  // Centred on its bounding box, smooth normals (the files have none), and white vertex colours
  // where the file has none, so that one program draws every mesh.
  function prepared(geometry) {
    geometry.computeBoundingBox();
    var centre = new THREE.Vector3();
    geometry.boundingBox.getCenter(centre);
    geometry.translate(-centre.x, -centre.y, -centre.z);
    geometry.computeVertexNormals();
    if (!geometry.attributes.color) {
      var white = new Float32Array(geometry.attributes.position.count * 3).fill(1);
      geometry.setAttribute('color', new THREE.BufferAttribute(white, 3));
    }
    return geometry;
  }

  // The panel's colour, or white: it multiplies the vertex colours.
  function material(colour, extra) {
    var options = { color: new THREE.Color(colour || '#ffffff'), vertexColors: THREE.VertexColors,
                    side: THREE.DoubleSide, wireframe: wireframe.checked };
    Object.assign(options, extra || {});
    return new THREE.MeshLambertMaterial(options);
  }

  // A view's scene: the mesh, a dim sky light and a light at the camera (draw() moves it).
  function lit(mesh) {
    var scene = new THREE.Scene(), light = new THREE.DirectionalLight(0xffffff, 0.6);
    scene.background = background;
    scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.65), light, mesh);
    return { scene: scene, light: light, meshes: [mesh], overlay: null };
  }

  function show(index) {
    var entry = data.entries[index], geometries = loaded[index];
    views = entry.panels.map(function (panel) {
      var view = lit(new THREE.Mesh(geometries[panel.mesh], material(panel.colour)));
      if (panel.overlay) {
        view.overlay = new THREE.Mesh(geometries[panel.overlay], material('#3b6fd4',
          { transparent: true, opacity: 0.35, depthWrite: false }));
        view.overlay.visible = overlay.checked;
        view.scene.add(view.overlay);
        view.meshes.push(view.overlay);
      }
      return view;
    });
    shown = index;
    labels(entry);
    resize();
    document.documentElement.dataset.viewerShown = String(index);
    if (window.smplsynthViewerReadyAt === undefined) window.smplsynthViewerReadyAt = performance.now();
  }

  // The views' titles above the canvas, the legend and the entry's mesh files below it.
  function labels(entry) {
    var titles = document.getElementById('viewer-titles');
    titles.textContent = '';
    entry.panels.forEach(function (panel) {
      var div = document.createElement('div');
      div.textContent = panel.title;
      titles.appendChild(div);
    });
    var legend = document.getElementById('viewer-legend');
    legend.textContent = '';
    if (entry.legend) {
      var l = entry.legend;
      legend.appendChild(document.createTextNode(l.title + ': ' + l.low_mm.toFixed(1) + ' mm'));
      var bar = document.createElement('span');
      bar.className = 'bar';
      legend.appendChild(bar);
      legend.appendChild(document.createTextNode(l.high_mm.toFixed(1) + ' mm and more'));
    }
    var files = document.getElementById('viewer-files');
    files.textContent = 'glTF binary: ';
    entry.files.forEach(function (file, k) {
      var a = document.createElement('a');
      a.href = file;
      a.textContent = file.split('/').pop();
      files.appendChild(a);
      if (k + 1 < entry.files.length) files.appendChild(document.createTextNode(', '));
    });
    document.getElementById('viewer-overlay').parentNode.style.visibility =
      entry.panels.some(function (p) { return p.overlay; }) ? 'visible' : 'hidden';
  }

  function resize() {
    var width = canvas.clientWidth, height = canvas.clientHeight;
    renderer.setSize(width, height, false);
    camera.aspect = width / Math.max(views.length, 1) / height;
    camera.updateProjectionMatrix();
    draw();
  }

  function draw() {
    var width = canvas.clientWidth, height = canvas.clientHeight, n = Math.max(views.length, 1);
    views.forEach(function (view, k) {
      var x = Math.round(k * width / n), w = Math.round((k + 1) * width / n) - x;
      renderer.setViewport(x, 0, w, height);
      renderer.setScissor(x, 0, w, height);
      view.light.position.copy(camera.position);  // the light follows the camera
      renderer.render(view.scene, camera);
    });
  }

  function request(index) {
    if (loaded[index]) return show(index);
    if (requested[index]) return;  // its meshes are on their way
    requested[index] = true;
    var script = document.createElement('script');
    script.src = data.entries[index].script;
    script.onerror = function () { console.error('viewer: cannot load ' + script.src); };
    document.body.appendChild(script);
  }

  data.entries.forEach(function (entry, index) {
    var option = document.createElement('option');
    option.value = String(index);
    option.textContent = entry.label;
    select.appendChild(option);
  });
  select.addEventListener('change', function () { request(Number(select.value)); });
  wireframe.addEventListener('change', function () {
    views.forEach(function (view) {
      view.meshes.forEach(function (mesh) { mesh.material.wireframe = wireframe.checked; });
    });
    draw();
  });
  overlay.addEventListener('change', function () {
    views.forEach(function (view) { if (view.overlay) view.overlay.visible = overlay.checked; });
    draw();
  });
  window.addEventListener('resize', function () { if (shown >= 0) resize(); });
  // The program every mesh is drawn with, compiled while the first entry's meshes load.
  var triangle = new THREE.BufferGeometry();
  triangle.setAttribute('position', new THREE.BufferAttribute(new Float32Array(9), 3));
  prepared(triangle);
  renderer.compile(lit(new THREE.Mesh(triangle, material())).scene, camera);
  early.forEach(add);
  if (data.entries.length > 0) request(0);
})();
