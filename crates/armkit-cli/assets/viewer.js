// armkit viewer: plays link poses precomputed by armkit (no kinematics here). z is up.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("armkit-data").textContent);
  const slider = document.getElementById("time");
  const counter = document.getElementById("counter");
  const playButton = document.getElementById("play");

  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  document.body.prepend(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf3f4f6);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x80889a, 0.8));
  const sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(2, -3, 5);
  scene.add(sun);
  const grid = new THREE.GridHelper(4, 40, 0x8a93a3, 0xd3d7de);
  grid.rotation.x = Math.PI / 2;
  scene.add(grid, new THREE.AxesHelper(0.25));

  function geometry(shape) {
    switch (shape.kind) {
      case "box":
        return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
      case "cylinder":
        return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 32).rotateX(Math.PI / 2);
      case "capsule":
        return new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 24).rotateX(Math.PI / 2);
      case "sphere":
        return new THREE.SphereGeometry(shape.radius, 32, 16);
      case "mesh": {
        const g = new THREE.BufferGeometry();
        g.setAttribute("position", new THREE.Float32BufferAttribute(shape.vertices, 3));
        g.setIndex(shape.indices);
        g.computeVertexNormals();
        return g;
      }
    }
    throw new Error("unknown shape kind " + shape.kind);
  }

  function place(object, position, wxyz) {
    object.position.fromArray(position);
    object.quaternion.set(wxyz[1], wxyz[2], wxyz[3], wxyz[0]);
  }

  function element(item) {
    const material = new THREE.MeshStandardMaterial({
      color: item.color, roughness: 0.6, metalness: 0.1,
      flatShading: item.shape.kind === "mesh",
      transparent: item.opacity < 1, opacity: item.opacity,
    });
    const mesh = new THREE.Mesh(geometry(item.shape), material);
    mesh.name = item.name;
    place(mesh, item.position, item.quaternion_wxyz);
    return mesh;
  }

  // Everything the camera frames; the grid and axes stay outside.
  const content = new THREE.Group();
  scene.add(content);
  const bodies = data.bodies.map(function (body) {
    const group = new THREE.Group();
    group.name = body.name;
    body.items.forEach(function (item) { group.add(element(item)); });
    content.add(group);
    return group;
  });
  data.scene.forEach(function (item) { content.add(element(item)); });
  data.paths.forEach(function (path) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(path.points, 3));
    const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: path.color }));
    line.name = path.name;
    content.add(line);
  });

  const frameCount = data.poses.length;
  let frame = 0;
  slider.max = String(frameCount - 1);

  function show(k) {
    frame = k;
    const pose = data.poses[k];
    for (let j = 1; j < bodies.length; j++) {
      const o = 7 * (j - 1);
      bodies[j].position.set(pose[o], pose[o + 1], pose[o + 2]);
      bodies[j].quaternion.set(pose[o + 4], pose[o + 5], pose[o + 6], pose[o + 3]);
    }
    slider.value = String(k);
    counter.textContent = "frame " + (k + 1) + " / " + frameCount +
      " \u00b7 t = " + (k * data.dt).toFixed(2) + " s";
  }
  show(0);

  // Orbit camera: drag to turn, shift- or right-drag to pan, wheel to zoom.
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
  camera.up.set(0, 0, 1);
  const bounds = new THREE.Box3().setFromObject(content);
  const radius = Math.max(bounds.getSize(new THREE.Vector3()).length() / 2, 0.2);
  const view = {
    target: bounds.getCenter(new THREE.Vector3()),
    distance: 1.1 * radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)),
    azimuth: -Math.PI / 3,
    elevation: 0.4,
  };

  function updateCamera() {
    const c = Math.cos(view.elevation);
    camera.position.set(
      view.target.x + view.distance * c * Math.cos(view.azimuth),
      view.target.y + view.distance * c * Math.sin(view.azimuth),
      view.target.z + view.distance * Math.sin(view.elevation));
    camera.lookAt(view.target);
  }
  updateCamera();

  const canvas = renderer.domElement;
  let drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
      const scale = view.distance / canvas.clientHeight;
      view.target.addScaledVector(right, -dx * scale).addScaledVector(up, dy * scale);
    } else {
      view.azimuth -= 0.008 * dx;
      view.elevation = THREE.MathUtils.clamp(view.elevation + 0.008 * dy, -1.5, 1.5);
    }
    updateCamera();
  });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    view.distance *= Math.exp(0.001 * e.deltaY);
    updateCamera();
  }, { passive: false });
  canvas.addEventListener("contextmenu", function (e) { e.preventDefault(); });

  function resize() {
    renderer.setSize(window.innerWidth, window.innerHeight);
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
  }
  window.addEventListener("resize", resize);
  resize();

  let playing = frameCount > 1;
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? "Pause" : "Play";
  }
  setPlaying(playing);
  playButton.addEventListener("click", function () { setPlaying(!playing); });
  slider.addEventListener("input", function () {
    setPlaying(false);
    show(Number(slider.value));
  });

  document.getElementById("info").textContent = [data.title,
    "geometry: " + data.geometry].concat(data.notes).join("\n");

  let last = null, elapsed = 0;
  function tick(now) {
    if (playing && last !== null) {
      elapsed += (now - last) / 1000;
      const steps = Math.floor(elapsed / data.dt);
      if (steps > 0) {
        elapsed -= steps * data.dt;
        show((frame + steps) % frameCount);
      }
    }
    last = now;
    renderer.render(scene, camera);
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);
  if (document.body.dataset.status === "loading") document.body.dataset.status = "ok";
})();
