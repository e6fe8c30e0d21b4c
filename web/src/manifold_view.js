// The eigenmanifold of one generator as a surface in (q_i, q_j, q_k'): one closed orbit per energy, neighbouring
// orbits joined by triangles; the chosen orbit drawn on top. Axes are scaled to a unit cube and labelled with ranges.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { orbitOf } from './orbits.js';

const PHASES = 64;
// Surface colour of an orbit by its energy as a fraction of the largest: blue (low) to orange (high).
const HUE_LOW = 0.62, HUE_SPAN = 0.55;
const energyHue = (fraction) => HUE_LOW - HUE_SPAN * fraction;
const DEG = 180 / Math.PI;

// Resamples a full orbit at PHASES equal fractions of its period: [[x, y, z] in display units].
function loop(orbit, i, j, k) {
  const out = [];
  for (let p = 0; p < PHASES; ++p) {
    const tau = orbit.period * p / PHASES;
    let s = 0;
    while (s + 2 < orbit.t.length && orbit.t[s + 1] <= tau) ++s;
    const span = orbit.t[s + 1] - orbit.t[s], w = span > 0 ? (tau - orbit.t[s]) / span : 0;
    const at = (rows, c) => rows[s][c] + w * (rows[s + 1][c] - rows[s][c]);
    out.push([at(orbit.q, i) * DEG, at(orbit.q, j) * DEG, at(orbit.dq, k) * DEG]);
  }
  return out;
}

// A text sprite 0.085 units tall, as wide as its text, anchored at (ax, 0.5) of its own box.
function label(text, ax) {
  const canvas = document.createElement('canvas');
  const g = canvas.getContext('2d');
  const font = '36px system-ui, sans-serif';
  g.font = font;
  canvas.width = Math.ceil(g.measureText(text).width) + 8;
  canvas.height = 48;
  g.font = font;
  g.fillStyle = '#dfe6ee';
  g.textBaseline = 'middle';
  g.fillText(text, 4, 24);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
  sprite.scale.set(0.085 * canvas.width / canvas.height, 0.085, 1);
  sprite.center.set(ax, 0.5);
  return sprite;
}

export class ManifoldView {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.renderer.domElement.setAttribute('aria-label', 'eigenmanifold surface: drag to turn');
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x161d27);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.75, -2.1, 1.25); // far enough that the axis labels stay inside the view
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, -0.06);
    this.controls.update();
    this.needsRender = true; // drawn on demand: after new content, a turn of the camera or a resize
    this.controls.addEventListener('change', () => { this.needsRender = true; });
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 2.5));
    const box = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(1, 1, 1)),
      new THREE.LineBasicMaterial({ color: 0x4a5a70 }));
    this.scene.add(box);
    this.content = new THREE.Group();
    this.scene.add(this.content);
    this.pointCount = 0;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.container;
    if (!w || !h) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.needsRender = true;
  }

  // generator: a result generator; chosen: the selected point index; joint indices i, j (positions), k (velocity);
  // names: joint names for the axis labels.
  show(generator, chosen, [i, j, k], names) {
    this.content.clear();
    this.needsRender = true;
    const loops = [];
    generator?.points.forEach((_, index) => {
      const orbit = orbitOf(generator, index);
      if (orbit) loops.push({ index, ring: loop(orbit, i, j, k) });
    });
    this.pointCount = loops.length;
    this.container.dataset.orbits = String(loops.length);
    this.legend(loops.length ? Math.max(...loops.map((l) => generator.points[l.index].energy)) : null);
    if (loops.length < 1) return;

    const all = loops.flatMap((l) => l.ring);
    const lo = [0, 1, 2].map((c) => Math.min(...all.map((p) => p[c])));
    const hi = [0, 1, 2].map((c) => Math.max(...all.map((p) => p[c])));
    const toUnit = (p) => p.map((v, c) => (hi[c] - lo[c] > 1e-12 ? (v - lo[c]) / (hi[c] - lo[c]) - 0.5 : 0));

    const positions = [], colors = [], indices = [];
    const energies = loops.map((l) => generator.points[l.index].energy);
    const eMax = Math.max(...energies, 1e-12);
    const color = new THREE.Color();
    loops.forEach((l, r) => {
      color.setHSL(energyHue(energies[r] / eMax), 0.75, 0.55);
      for (const p of l.ring) { positions.push(...toUnit(p)); colors.push(color.r, color.g, color.b); }
    });
    for (let r = 0; r + 1 < loops.length; ++r) {
      for (let p = 0; p < PHASES; ++p) {
        const a = r * PHASES + p, b = r * PHASES + (p + 1) % PHASES, c = a + PHASES, d = b + PHASES;
        indices.push(a, b, d, a, d, c);
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
    geometry.setIndex(indices);
    geometry.computeVertexNormals();
    this.content.add(new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
      vertexColors: true, side: THREE.DoubleSide, transparent: true, opacity: 0.85 })));

    const selected = loops.find((l) => l.index === chosen);
    if (selected) {
      const ring = selected.ring.map((p) => new THREE.Vector3(...toUnit(p)));
      this.content.add(new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(ring),
        new THREE.LineBasicMaterial({ color: 0xffffff })));
    }

    const names3 = [`${names[i]} [deg]`, `${names[j]} [deg]`, `${names[k]}' [deg/s]`];
    // beside the middle of the x and y edges, above the top of the z edge; anchored so they grow into the view
    const places = [[[0, -0.62, -0.6], 0.5], [[0.6, 0.1, -0.62], 0.1], [[-0.5, -0.5, 0.62], 0]];
    names3.forEach((text, c) => {
      const [position, ax] = places[c];
      const sprite = label(`${text}  ${lo[c].toFixed(0)} .. ${hi[c].toFixed(0)}`, ax);
      sprite.position.fromArray(position);
      this.content.add(sprite);
    });
  }

  // The colour legend: energy 0 .. eMax_J along the surface's hues; hidden with null.
  legend(eMax_J) {
    const el = this.container.querySelector('.energy-legend');
    if (!el) return;
    el.hidden = eMax_J === null;
    if (eMax_J === null) return;
    const stops = [0, 0.25, 0.5, 0.75, 1].map((f) => `hsl(${(energyHue(f) * 360).toFixed(0)} 75% 55%)`);
    el.querySelector('i').style.background = `linear-gradient(90deg, ${stops.join(', ')})`;
    el.querySelector('span').textContent = 'E 0';
    el.querySelector('span:last-child').textContent = `${eMax_J.toFixed(2)} J`;
  }

  render() {
    if (!this.needsRender || !this.container.clientWidth) return;
    this.needsRender = false;
    this.renderer.render(this.scene, this.camera);
  }
}
