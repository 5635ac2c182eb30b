// The 3-D viewer of report.html (three.js r111, Debian's libjs-three): the final map's surface in
// the scene's colours, its frontier green, the unobserved ground truth as red points, the camera's
// path and the view targets as frustums, and each object model of an object run in its own
// colour. Reads window.VANTAGE_REPORT_DATA (report/data.js: the run's PLY files, base64-encoded).
// Sets window.vantageViewer = {ready, load_ms, ...} once the first frame is drawn, for tests.
(function () {
  'use strict';
  const t0 = performance.now();
  const status = document.getElementById('viewer-status');
  const box = document.getElementById('viewer');

  // Matplotlib's colour cycle, as the plots use (the report's palette for object models).
  const kObjectColors = [0x1f77b4, 0xd62728, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x17becf,
                         0xbcbd22, 0x7f7f7f];
  const kFrontier = 0x00ff00, kUnobserved = 0xff0000, kPath = 0x1f77b4, kViews = 0xff7f0e;

  function bytesOf(base64) {
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return bytes;
  }

  // A binary little-endian PLY: {element name: {property name: typed array}} (a list property:
  // a flat array of its items, each list of 3: the faces of a triangle mesh).
  function parsePly(bytes, name) {
    const marker = 'end_header\n';
    let end = -1;
    for (let i = 0; i + marker.length <= Math.min(bytes.length, 1 << 16); ++i) {
      let match = true;
      for (let k = 0; k < marker.length && match; ++k) match = bytes[i + k] === marker.charCodeAt(k);
      if (match) { end = i + marker.length; break; }
    }
    if (end < 0) throw new Error(name + ': no PLY header');
    const lines = new TextDecoder().decode(bytes.subarray(0, end)).split('\n');
    if (lines[0] !== 'ply' || lines[1] !== 'format binary_little_endian 1.0')
      throw new Error(name + ': expected a binary little-endian PLY');
    const sizes = {char: 1, uchar: 1, short: 2, ushort: 2, int: 4, uint: 4, float: 4, double: 8,
                   int8: 1, uint8: 1, int16: 2, uint16: 2, int32: 4, uint32: 4, float32: 4,
                   float64: 8};
    const elements = [];
    for (const line of lines) {
      const w = line.trim().split(/\s+/);
      if (w[0] === 'element') elements.push({name: w[1], count: parseInt(w[2], 10), props: []});
      else if (w[0] === 'property' && w[1] === 'list')
        elements[elements.length - 1].props.push({name: w[4], count: w[2], type: w[3], list: true});
      else if (w[0] === 'property')
        elements[elements.length - 1].props.push({name: w[2], type: w[1], list: false});
    }
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const read = {
      char: (o) => view.getInt8(o), int8: (o) => view.getInt8(o),
      uchar: (o) => view.getUint8(o), uint8: (o) => view.getUint8(o),
      short: (o) => view.getInt16(o, true), int16: (o) => view.getInt16(o, true),
      ushort: (o) => view.getUint16(o, true), uint16: (o) => view.getUint16(o, true),
      int: (o) => view.getInt32(o, true), int32: (o) => view.getInt32(o, true),
      uint: (o) => view.getUint32(o, true), uint32: (o) => view.getUint32(o, true),
      float: (o) => view.getFloat32(o, true), float32: (o) => view.getFloat32(o, true),
      double: (o) => view.getFloat64(o, true), float64: (o) => view.getFloat64(o, true),
    };
    let offset = end;
    const out = {};
    for (const e of elements) {
      const arrays = {};
      for (const p of e.props)
        arrays[p.name] = p.list ? new Int32Array(3 * e.count) : new Float32Array(e.count);
      for (let i = 0; i < e.count; ++i) {
        for (const p of e.props) {
          if (p.list) {
            const n = read[p.count](offset);
            offset += sizes[p.count];
            if (n !== 3) throw new Error(name + ': expected triangles, found a face of ' + n);
            for (let k = 0; k < 3; ++k) {
              arrays[p.name][3 * i + k] = read[p.type](offset);
              offset += sizes[p.type];
            }
          } else {
            arrays[p.name][i] = read[p.type](offset);
            offset += sizes[p.type];
          }
        }
      }
      out[e.name] = arrays;
    }
    if (offset !== bytes.length) throw new Error(name + ': ' + (bytes.length - offset) +
                                                 ' bytes after the last element');
    return out;
  }

  // Non-indexed triangles of a labeled mesh PLY whose face label is `label` (all when null),
  // coloured by vertex colour (or one colour).
  function triangles(ply, label) {
    const v = ply.vertex, f = ply.face;
    const count = f.vertex_indices.length / 3;
    let n = 0;
    for (let t = 0; t < count; ++t) if (label === null || f.label[t] === label) ++n;
    const pos = new Float32Array(9 * n), col = new Float32Array(9 * n);
    let w = 0;
    for (let t = 0; t < count; ++t) {
      if (label !== null && f.label[t] !== label) continue;
      for (let k = 0; k < 3; ++k) {
        const i = f.vertex_indices[3 * t + k];
        pos[w] = v.x[i]; pos[w + 1] = v.y[i]; pos[w + 2] = v.z[i];
        col[w] = v.red[i] / 255; col[w + 1] = v.green[i] / 255; col[w + 2] = v.blue[i] / 255;
        w += 3;
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
    g.computeVertexNormals();
    return {geometry: g, count: n};
  }

  function main() {
    const data = window.VANTAGE_REPORT_DATA;
    if (!data) throw new Error('report/data.js did not load');
    const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.localClippingEnabled = true;
    box.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(0.3, 0.5, 1.0);
    scene.add(sun);
    const fill = new THREE.DirectionalLight(0xffffff, 0.25);
    fill.position.set(-0.4, -0.6, 0.3);
    scene.add(fill);

    const layers = {};
    const bounds = new THREE.Box3();
    const ceiling = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
    const stats = {surface_triangles: 0, frontier_triangles: 0, unobserved_points: 0,
                   path_points: 0, view_targets: 0, objects: 0};
    const files = data.files || {};
    if (files['final_map.ply']) {
      const ply = parsePly(bytesOf(files['final_map.ply']), 'final_map.ply');
      const surface = triangles(ply, 0), frontier = triangles(ply, 1);
      stats.surface_triangles = surface.count;
      stats.frontier_triangles = frontier.count;
      layers.surface = new THREE.Mesh(surface.geometry, new THREE.MeshLambertMaterial({
        vertexColors: THREE.VertexColors, side: THREE.FrontSide, clippingPlanes: [ceiling]}));
      layers.frontier = new THREE.Mesh(frontier.geometry, new THREE.MeshLambertMaterial({
        color: kFrontier, emissive: 0x007700, side: THREE.FrontSide, clippingPlanes: [ceiling]}));
      for (const m of [layers.surface, layers.frontier]) {
        m.geometry.computeBoundingBox();
        if (m.geometry.boundingBox && isFinite(m.geometry.boundingBox.min.x))
          bounds.union(m.geometry.boundingBox);
      }
    }
    if (files['unobserved.ply']) {
      const v = parsePly(bytesOf(files['unobserved.ply']), 'unobserved.ply').vertex;
      const pos = new Float32Array(3 * v.x.length);
      for (let i = 0; i < v.x.length; ++i) {
        pos[3 * i] = v.x[i]; pos[3 * i + 1] = v.y[i]; pos[3 * i + 2] = v.z[i];
      }
      stats.unobserved_points = v.x.length;
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
      layers.unobserved = new THREE.Points(g, new THREE.PointsMaterial(
          {color: kUnobserved, size: 2, sizeAttenuation: false, clippingPlanes: [ceiling]}));
    }
    const path = data.path_m || [];
    if (path.length >= 6) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(path, 3));
      layers.path = new THREE.Line(g, new THREE.LineBasicMaterial({color: kPath}));
      stats.path_points = path.length / 3;
    }
    const views = data.views || [];
    if (views.length > 0) {
      // A frustum 0.1 m deep with a Kinect's field of view (58 x 45 degrees), in the optical
      // frame: z forward, x right, y down.
      const d = 0.1, hx = d * Math.tan(29 * Math.PI / 180), hy = d * Math.tan(22.5 * Math.PI / 180);
      const corners = [[-hx, -hy, d], [hx, -hy, d], [hx, hy, d], [-hx, hy, d]];
      const pos = [];
      const q = new THREE.Quaternion(), p = new THREE.Vector3(), c = new THREE.Vector3();
      for (const v of views) {
        p.set(v[0], v[1], v[2]);
        q.set(v[4], v[5], v[6], v[3]);
        const world = corners.map((k) => c.set(k[0], k[1], k[2]).applyQuaternion(q).add(p).clone());
        for (let k = 0; k < 4; ++k) {
          pos.push(p.x, p.y, p.z, world[k].x, world[k].y, world[k].z);
          const n = world[(k + 1) % 4];
          pos.push(world[k].x, world[k].y, world[k].z, n.x, n.y, n.z);
        }
      }
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
      layers.views = new THREE.LineSegments(g, new THREE.LineBasicMaterial({color: kViews}));
      stats.view_targets = views.length;
    }
    (data.objects || []).forEach((o, i) => {
      if (!files[o.file]) return;
      const color = kObjectColors[i % kObjectColors.length];
      const mesh = triangles(parsePly(bytesOf(files[o.file]), o.file), null);
      layers['object-' + o.id] = new THREE.Mesh(mesh.geometry, new THREE.MeshLambertMaterial({
        color: color, side: THREE.FrontSide, polygonOffset: true, polygonOffsetFactor: -2,
        polygonOffsetUnits: -2, clippingPlanes: [ceiling]}));
      const swatch = document.querySelector('[data-object-swatch="' + o.id + '"]');
      if (swatch) swatch.style.background = '#' + color.toString(16).padStart(6, '0');
      ++stats.objects;
    });
    for (const name in layers) scene.add(layers[name]);
    if (bounds.isEmpty()) bounds.setFromCenterAndSize(new THREE.Vector3(), new THREE.Vector3(2, 2, 2));
    const size = bounds.getSize(new THREE.Vector3()), center = bounds.getCenter(new THREE.Vector3());
    ceiling.constant = bounds.max.z - 0.05 * size.z;

    // From above a corner of the map, outside it, looking at its centre. Triangles face free space
    // (counter-clockwise seen from there) and only their front is drawn: the walls and ceiling
    // between the camera and the room are not, and the room is seen from outside.
    const camera = new THREE.PerspectiveCamera(50, 1, 0.01, 20 * size.length());
    camera.up.set(0, 0, 1);
    camera.position.set(center.x - 0.8 * size.x, center.y - 0.8 * size.y, center.z + 1.1 * size.z);
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.set(center.x, center.y, center.z - 0.2 * size.z);
    controls.update();

    function render() { renderer.render(scene, camera); }
    function resize() {
      const w = box.clientWidth, h = box.clientHeight;
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      render();
    }
    controls.addEventListener('change', render);
    window.addEventListener('resize', resize);
    for (const input of document.querySelectorAll('#toggles input[type=checkbox]')) {
      const name = input.id.replace(/^toggle-/, '');
      const apply = () => {
        if (name === 'ceiling') {
          ceiling.constant = input.checked ? bounds.max.z - 0.05 * size.z : Infinity;
        } else if (layers[name]) {
          layers[name].visible = input.checked;
        } else {
          input.disabled = true;  // nothing of that kind in this run
        }
        render();
      };
      input.addEventListener('change', apply);
      apply();
    }
    resize();
    const load_ms = performance.now() - t0;
    const since_navigation_ms = performance.now();
    status.textContent = stats.surface_triangles + ' surface and ' + stats.frontier_triangles +
        ' frontier triangles, ' + stats.unobserved_points + ' unobserved points, ' +
        stats.view_targets + ' view targets; shown in ' + Math.round(since_navigation_ms) +
        ' ms after the page opened.';
    window.vantageViewer = Object.assign({ready: true, load_ms: load_ms,
                                          since_navigation_ms: since_navigation_ms}, stats);
  }

  try {
    main();
  } catch (e) {
    status.textContent = 'The viewer failed: ' + e.message;
    console.error('vantage viewer: ' + e.message);
    window.vantageViewer = {ready: false, error: e.message};
  }
})();
