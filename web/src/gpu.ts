/**
 * Step 7 of the deformation on the GPU with WebGPU (docs/math.md#step-7-per-point): the stored
 * coordinates are uploaded once to storage buffers, and every frame uploads only the pose's
 * coefficients (a few kB) and runs a compute pass that writes the deformed positions (and the
 * vertex normals of the deformed mesh) into GPU buffers. Every method and mode of the CPU
 * deformer: Somigliana at blend 0 and blend > 0 (the per-point `M(x)` and its solve on the GPU),
 * every bulging mode and both rotation modes, Green and MVC, in 2D and 3D. The GPU computes in
 * f32.
 *
 * ```ts
 * await init();
 * using d = CageDeformer.create(cage, points);
 * const gpu = await GPUDeformer.create(d, { cage });
 * const moved = await gpu.deform(deformedCage, { blend: 0.5 });
 * ```
 *
 * `createDeformer` picks the GPU when WebGPU and an adapter exist, else the CPU worker pool,
 * and says which and why; when the GPU's device is lost, the CPU takes over and says so.
 * @module somigliana/gpu
 */
// The entry only: the device (gpu-device.ts), the sources and pose coefficients
// (gpu-source.ts), the buffers (gpu-upload.ts), the compute passes (gpu-pipeline.ts, with the
// WGSL in gpu-shaders.ts), the read-back (gpu-readback.ts), the deformer (gpu-deformer.ts) and
// the choice of GPU or CPU (gpu-auto.ts).
import type { Method } from './codes.generated.js';
import type { DeformParams } from './deformer.js';

export type { DeformParams, Method };
export { adapterName, requestGPUDevice } from './gpu-device.js';
export type { GPURows } from './gpu-source.js';
export type { GPUFrameTime } from './gpu-readback.js';
export { GPUDeformer, type GPUDeformerOptions } from './gpu-deformer.js';
export { createDeformer, withCpuFallback, type AutoDeformer, type AutoDeformerOptions, type CPUDeform } from './gpu-auto.js';
