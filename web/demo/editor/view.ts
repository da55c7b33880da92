// One 3D view of the editor: a canvas with its renderer and scene (the deformed mesh, the cage
// helper, a ground grid, lights). The side-by-side mode shows two views sharing one camera.
import {
  Box3,
  Color,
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
import type { BufferGeometry } from 'three';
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
    this.cage = createCageHelper(cage);
    this.scene.add(this.cage);
    const box = new Box3().setFromArray(Array.from(cage.positions));
    const size = box.getSize(new Vector3());
    const extent = Math.max(size.x, size.z) * 2.2;
    const divisions = Math.max(4, Math.round(extent / (Math.max(size.x, size.y, size.z) / 4)));
    this.grid = new GridHelper(extent, divisions, 0xb8bfcc, 0xd9dee6);
    this.grid.position.set((box.min.x + box.max.x) / 2, box.min.y - 0.05 * size.y, (box.min.z + box.max.z) / 2);
    this.scene.add(this.grid);
  }

  private clearModel(): void {
    if (this.mesh) this.scene.remove(this.mesh);
    this.target?.dispose();
    if (this.cage) {
      this.scene.remove(this.cage);
      this.cage.dispose();
    }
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
