// What tests/browser/editor-anim.spec.mjs reads from the editor's files (OBJ vertices, the
// entries of a tar archive), its difference measure, and the watch it keeps on the page's main
// thread while an export runs.

/** The `v` lines' x, y, z of OBJ text, flat. */
export const objVertices = (text) =>
  text
    .split('\n')
    .filter((l) => /^v\s/.test(l))
    .flatMap((l) => l.trim().split(/\s+/).slice(1, 4).map(Number));

/** The largest difference of two flat arrays (Infinity when their lengths differ). */
export const maxDiff = (a, b) => {
  let m = a.length === b.length ? 0 : Infinity;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
};

/** The files of a tar archive (ustar headers, as the editor writes them). */
export function untar(bytes) {
  const entries = [];
  for (let at = 0; at + 512 <= bytes.length; ) {
    const name = bytes.subarray(at, at + 100).toString('utf8').replace(/\0.*$/s, '');
    if (!name) break;
    const size = parseInt(bytes.subarray(at + 124, at + 136).toString('utf8'), 8);
    entries.push({ name, text: bytes.subarray(at + 512, at + 512 + size).toString('utf8') });
    at += 512 + Math.ceil(size / 512) * 512;
  }
  return entries;
}

/**
 * In the page (once): collects the main thread's long tasks (the long-task API: tasks over 50 ms)
 * into `window.__longTasks` and counts animation frames in `window.__frames`.
 */
export function watchMainThread() {
  if (window.__longTasks) return;
  window.__longTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
  }).observe({ type: 'longtask' });
  window.__frames = 0;
  const count = () => {
    window.__frames++;
    requestAnimationFrame(count);
  };
  requestAnimationFrame(count);
  // The traffic between the page and its workers: what each side sent, by message type, with the
  // file a 'done' message carries. The export's sampling and file writing are in its worker when
  // the page only sends 'start' and 'frame' and receives one 'cage' per frame and the file.
  window.__workerTraffic = [];
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (m, t) {
    if (m && typeof m.type === 'string') window.__workerTraffic.push({ from: 'page', type: m.type });
    return post.call(this, m, t);
  };
  const listen = Worker.prototype.addEventListener;
  Worker.prototype.addEventListener = function (type, fn, opts) {
    if (type !== 'message') return listen.call(this, type, fn, opts);
    return listen.call(this, type, (ev) => {
      const m = ev.data;
      if (m && typeof m.type === 'string') window.__workerTraffic.push({ from: 'worker', type: m.type, file: m.file instanceof Blob ? m.file.size : undefined });
      return fn.call(this, ev);
    }, opts);
  };
}
