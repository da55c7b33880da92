// The WebGPU device of the GPU deformer (somigliana/gpu): requesting one with the adapter's
// largest buffer limits, the adapter's name, and noticing that a device was lost. A lost device
// accepts every later call without an error and does nothing, so the deformers ask here before
// they trust one.
import { SomiglianaError } from './errors.js';

// The WebGPU flag values (fixed by the WebGPU specification), so that these modules also load
// where the globals GPUBufferUsage and GPUMapMode are missing.
export const USAGE = { MAP_READ: 0x1, COPY_SRC: 0x4, COPY_DST: 0x8, VERTEX: 0x20, UNIFORM: 0x40, STORAGE: 0x80, QUERY_RESOLVE: 0x200 } as const;
export const MAP_MODE_READ = 0x1;

/** The adapter's name: its description, else vendor, architecture and device. */
export function adapterName(adapter: GPUAdapter): string {
  const info = adapter.info;
  if (!info) return 'unknown adapter';
  return info.description || [info.vendor, info.architecture, info.device].filter(Boolean).join(' ') || 'unknown adapter';
}

/** Requests a WebGPU device with the adapter's largest buffer limits; rejects with a
 * `SomiglianaError` `gpu-unavailable` saying why when there is none. */
export async function requestGPUDevice(timestamps = true): Promise<{ device: GPUDevice; adapterName: string }> {
  const C = 'requestGPUDevice';
  const gpu = typeof navigator === 'undefined' ? undefined : navigator.gpu;
  if (!gpu) throw new SomiglianaError('gpu-unavailable', `${C}: WebGPU is not available here (no navigator.gpu)`);
  const adapter = await gpu.requestAdapter();
  if (!adapter) throw new SomiglianaError('gpu-unavailable', `${C}: navigator.gpu gave no adapter`);
  const features: GPUFeatureName[] = timestamps && adapter.features.has('timestamp-query') ? ['timestamp-query'] : [];
  const device = await adapter.requestDevice({
    requiredFeatures: features,
    requiredLimits: {
      maxStorageBufferBindingSize: adapter.limits.maxStorageBufferBindingSize,
      maxBufferSize: adapter.limits.maxBufferSize,
    },
  });
  return { device, adapterName: adapterName(adapter) };
}

/** Why each watched device was lost, once it was. */
const lostWhy = new WeakMap<GPUDevice, string>();
const watching = new WeakMap<GPUDevice, Promise<string>>();

/** The loss of a device in words: the browser's message, else the reason it gives. */
function describeLoss(info: GPUDeviceLostInfo): string {
  const text = (info.message || '').trim().replace(/\.$/, '');
  return text || (info.reason === 'destroyed' ? 'the device was destroyed' : 'no reason given');
}

/** Resolves with why `device` was lost (destroyed included), once it is; one watch per device,
 * shared by every deformer on it. */
export function deviceLost(device: GPUDevice): Promise<string> {
  let p = watching.get(device);
  if (!p) {
    p = device.lost.then((info) => {
      const why = describeLoss(info);
      lostWhy.set(device, why);
      return why;
    });
    watching.set(device, p);
  }
  return p;
}

/** Why a watched device (see `deviceLost`) was lost, or null while it works. */
export function lostReasonOf(device: GPUDevice): string | null {
  return lostWhy.get(device) ?? null;
}

/** The `gpu-lost` error of `component` on a device lost for `why`. */
export function lostError(component: string, why: string): SomiglianaError {
  return new SomiglianaError('gpu-lost', `${component}: the GPU device was lost (${why})`);
}

/**
 * After an operation on `device` failed: the `gpu-lost` error when the failure came from a lost
 * device, else null. The loss is reported by its own promise, which may settle after the failed
 * operation's; the queue of a lost device answers at once, so waiting for it decides which.
 */
export async function lossOf(device: GPUDevice, component: string): Promise<SomiglianaError | null> {
  const why = lostReasonOf(device) ?? (await Promise.race([deviceLost(device), device.queue.onSubmittedWorkDone().then(() => lostReasonOf(device))]));
  return why === null ? null : lostError(component, why);
}
