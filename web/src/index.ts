/**
 * Somigliana: cage deformation in 2D and 3D with Somigliana, Green and mean value
 * coordinates, computed by a Rust core compiled to WebAssembly.
 *
 * Call `await init()` once; then build a `Cage`, a deformer for your points (`CageDeformer`
 * with a `method`, or a named one such as `SomiglianaDeformer3D`), and call `deform` whenever
 * the cage moves. Objects that own wasm memory have `free()` / `dispose()` and `[Symbol.dispose]`.
 *
 * Other entries: `somigliana/three` (three.js adapter), `somigliana/worker` (a pool of Web
 * Workers that shards the points) and `somigliana/inline` (this entry with the `.wasm` embedded,
 * ready on import, for bundlers that cannot load `.wasm` files).
 * @module somigliana
 */
export { init, initSync, wasmUrl, compileWasm } from './wasm.js';
export { SomiglianaError, CageError } from './errors.js';
export { Cage } from './cage.js';
export { CageDeformer, DeformFrame, DEFAULT_PARAMS } from './deformer.js';
export type { Method, Bulging, Rotations, DeformParams, PrecomputeOptions } from './deformer.js';
export { pose2D, type Pose2D } from './pose2.js';
export { CageAnimation, INTERPOLATIONS, fitSimilarity, applySimilarity, frameTimes } from './animate.js';
export type { Interpolation, CageKey, Similarity, CageAnimationOptions } from './animate.js';
export { writeGlb, type GlbAnimation } from './gltf.js';
export {
  SomiglianaDeformer2D,
  SomiglianaDeformer3D,
  GreenDeformer2D,
  GreenDeformer3D,
  MVCDeformer2D,
  MVCDeformer3D,
} from './deformers.js';
export type { NamedDeformerOptions } from './deformers.js';
export { generateCage, generateCageSync, CageGenerationError } from './cagegen.js';
export type { GenerateCageOptions, GeneratedCage } from './cagegen.js';
export { parseObj, parseObjLine, writeObj, objPositions, objTriangles, ObjError } from './obj.js';
export type { ObjData, ObjRecord } from './obj.js';
export { describeCageError, faceRecords } from './cagemessage.js';
export type { CageOrigin, CageProblem } from './cagemessage.js';
