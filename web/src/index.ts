/**
 * Somigliana: cage deformation in 2D and 3D with Somigliana, Green and mean value
 * coordinates, computed by a Rust core compiled to WebAssembly.
 *
 * Call `await init()` once; then build a `Cage`, a `CageDeformer` for your points, and call
 * `deform` whenever the cage moves. Objects that own wasm memory have `dispose()`.
 * @packageDocumentation
 */
export { init, initSync, wasmUrl } from './wasm.js';
export { SomiglianaError, CageError } from './errors.js';
export { Cage } from './cage.js';
export { CageDeformer, DeformFrame, DEFAULT_PARAMS } from './deformer.js';
export type { Method, Bulging, DeformParams, PrecomputeOptions } from './deformer.js';
export { parseObj, writeObj, objPositions, ObjError } from './obj.js';
export type { ObjData } from './obj.js';
