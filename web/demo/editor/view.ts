// One 3D view of the editor: a canvas with its renderer and scene (the deformed mesh, the cage
// helper, a ground grid, lights). The side-by-side mode shows two views sharing one camera.
import {
  Box3,
  BufferAttribute,
  BufferGeometry,
  Color,
  DoubleSide,
  MeshBasicMaterial,
  DirectionalLight,
  GridHelper,
  HemisphereLight,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  Scene,
  Vector2,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { CageMeshDeformer, createCageHelper } from '../../src/three.ts';
import type { CageHelper } from '../../src/three.ts';
import type { CageArrays } from '../../src/pool.ts';

export const BACKGROUND = 0xf4f5f8;
const MESH_COLOURS = [0xe9804b, 0x4fa37a];

export class View {
  readonly canvas: HTMLCanvasElement;
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly controls: OrbitControls;
  readonly camera: PerspectiveCamera;
  target: CageMeshDeformer | null = null;
  mesh: Mesh | null = null;
  cage: CageHelper | null = null;
  /** Cage faces drawn over everything: red for an invalid rest cage, amber for a warning. */
  private marks: Mesh | null = null;
  private marked: { faces: ArrayLike<number>; list: number[]; colour: number } | null = null;
  private grid: GridHelper | null = null;
  private readonly material: MeshStandardMaterial;

  constructor(canvas: HTMLCanvasElement, camera: PerspectiveCamera, colour: number) {
    this.canvas = canvas;
    this.camera = camera;
    this.renderer = new WebGLRenderer({ canvas, antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.scene.background = new Color(BACKGROUND);
    this.scene.add(new HemisphereLight(0xffffff, 0x8a8f99, 1.6));
    const sun = new DirectionalLight(0xffffff, 2.2);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);
    const fill = new DirectionalLight(0xffffff, 0.6);
    fill.position.set(-4, 2, -3);
    this.scene.add(fill);
    this.material = new MeshStandardMaterial({ color: MESH_COLOURS[colour], roughness: 0.55, metalness: 0.05, flatShading: false });
    this.controls = new OrbitControls(camera, canvas);
    this.controls.enableDamping = false;
  }

  /** Puts a mesh (its geometry is owned by this view from now on) and a cage in the scene. */
  setModel(geometry: BufferGeometry, cage: CageArrays): void {
    this.clearModel();
    this.target = new CageMeshDeformer(geometry);
    this.mesh = new Mesh(this.target.geometry, this.material);
    this.scene.add(this.mesh);
    this.setCage(cage);
    const box = new Box3().setFromArray(Array.from(cage.positions));
    const size = box.getSize(new Vector3());
    const extent = Math.max(size.x, size.z) * 2.2;
    const divisions = Math.max(4, Math.round(extent / (Math.max(size.x, size.y, size.z) / 4)));
    this.grid = new GridHelper(extent, divisions, 0xb8bfcc, 0xd9dee6);
    this.grid.position.set((box.min.x + box.max.x) / 2, box.min.y - 0.05 * size.y, (box.min.z + box.max.z) / 2);
    this.scene.add(this.grid);
  }

  /** Replaces the cage helper (a cage of other faces: the cage edit mode). */
  setCage(cage: CageArrays): void {
    if (this.cage) {
      this.scene.remove(this.cage);
      this.cage.dispose();
    }
    this.cage = createCageHelper(cage);
    this.scene.add(this.cage);
    this.setMarks(cage.positions, cage.faces, []);
  }

  /** Draws the triangles `marked` of a cage in `colour` (none: nothing drawn). */
  setMarks(positions: ArrayLike<number>, faces: ArrayLike<number>, marked: number[], colour = 0xe0202a): void {
    this.marked = marked.length ? { faces, list: marked, colour } : null;
    if (this.marks) {
      this.scene.remove(this.marks);
      this.marks.geometry.dispose();
      (this.marks.material as MeshBasicMaterial).dispose();
      this.marks = null;
    }
    if (marked.length === 0) return;
    const tri = new Float32Array(9 * marked.length);
    marked.forEach((f, k) => {
      for (let c = 0; c < 3; c++) {
        const v = faces[3 * f + c];
        tri.set([positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]], 9 * k + 3 * c);
      }
    });
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(tri, 3));
    const m = new MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.55, side: DoubleSide, depthTest: false });
    this.marks = new Mesh(g, m);
    this.marks.renderOrder = 9;
    this.marks.name = 'cage-marks';
    this.scene.add(this.marks);
  }

  /** The marked faces follow the cage's vertices. */
  moveMarks(positions: ArrayLike<number>): void {
    const m = this.marked;
    if (m) this.setMarks(positions, m.faces, m.list, m.colour);
  }

  /** How many cage faces are drawn marked. */
  get markedCount(): number {
    return this.marks ? (this.marks.geometry.getAttribute('position').count / 3) : 0;
  }

  private clearModel(): void {
    if (this.mesh) this.scene.remove(this.mesh);
    this.target?.dispose();
    if (this.cage) {
      this.scene.remove(this.cage);
      this.cage.dispose();
    }
    this.setMarks([], [], []);
    if (this.grid) {
      this.scene.remove(this.grid);
      this.grid.geometry.dispose();
      (Array.isArray(this.grid.material) ? this.grid.material : [this.grid.material]).forEach((m) => m.dispose());
    }
    this.mesh = null;
    this.target = null;
    this.cage = null;
    this.grid = null;
  }

  /** Matches the drawing buffer to the canvas's CSS size; true when it changed. */
  resize(): boolean {
    const w = Math.max(1, this.canvas.clientWidth);
    const h = Math.max(1, this.canvas.clientHeight);
    const size = this.renderer.getSize(new Vector2());
    if (size.x === w && size.y === h) return false;
    this.renderer.setSize(w, h, false);
    return true;
  }

  /** Draws the scene; the camera's aspect and view offset are the caller's (views share a camera). */
  render(): void {
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.clearModel();
    this.material.dispose();
    this.controls.dispose();
    this.renderer.dispose();
  }
}
