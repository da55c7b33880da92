#!/usr/bin/env node
// The GPU section of `npm run bench:browser` (scripts/bench-browser.mjs imports this module and
// calls benchBrowser(ctx), the interface documented at the top of that script); also runs alone:
//
//   node scripts/bench-browser-gpu.mjs [--json] [--quick]
//
// For each case (the horse at ../shared/data/horse when present, and the project's largest
// model, public/models/star) at blend 0 and 0.5, in headless Chromium with WebGPU
// (--enable-unsafe-webgpu: its own browser, since the main script's has no WebGPU): the GPU
// pass (timestamp queries where the adapter has them, else submit to done), a whole GPU frame
// with the read-back of the positions, the upload of the rows, the CPU DeformerPool with 1 and
// with every worker, and maxDeviation, the largest |GPU − CPU f64| relative to the cage
// diameter. The in-page work is `bench` of tests/browser/gpu.page.mjs. Targets (for a real
// GPU): the horse at blend 0.5 in ≤ 2 ms per frame, 1 000 000 points at blend 0 in ≤ 10 ms
// (not measured: see the last line it prints), and maxDeviation ≤ 1e-5 on any adapter. Each
// is printed beside its figure with the adapter's name; on a software adapter (SwiftShader,
// llvmpipe, WARP, or one WebGPU reports as a fallback adapter) the speed targets are marked as
// not applying, since its figures only prove the path.
import { availableParallelism } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS } from '../tests/browser/chromium.mjs';
import { ensureBrowser } from '../tests/browser/find-browser.mjs';
import { benchCases, serveCases, startVite } from './bench-cases.mjs';

const TARGETS = { horseBlend05Ms: ['<=', 2], millionBlend0Ms: ['<=', 10], maxDeviation: ['<=', 1e-5] };

/** A software adapter: WebGPU's fallback flag, or the name of a CPU renderer. */
const SOFTWARE = /swiftshader|llvmpipe|lavapipe|softpipe|microsoft basic render|\bwarp\b|software/i;

/** The section: `ctx` as scripts/bench-browser.mjs documents it. */
export async function benchBrowser(ctx) {
  const { root, quick, say, baseUrl, cases } = ctx;
  const target = ctx.target ?? ((v, op, goal) => ((op === '<=' ? v <= goal : v >= goal) ? 'ok' : 'MISSED'));
  const browser = await chromium.launch({ executablePath: ensureBrowser(), args: [...CHROMIUM_ARGS, '--enable-unsafe-webgpu'], headless: true });
  try {
    const context = await browser.newContext();
    await ctx.serveCases(context);
    const page = await context.newPage();
    await page.goto(new URL('models/MODELS.md', baseUrl).href);
    const found = await page.evaluate(async () => {
      const a = navigator.gpu && (await navigator.gpu.requestAdapter());
      if (!a) return null;
      const i = a.info ?? {};
      const name = i.description || [i.vendor, i.architecture, i.device].filter(Boolean).join(' ') || 'unknown adapter';
      return { name, fallback: !!(i.isFallbackAdapter ?? a.isFallbackAdapter), words: [i.vendor, i.architecture, i.device, i.description].filter(Boolean).join(' ') };
    });
    if (!found) {
      say('\ngpu: no WebGPU adapter in this Chromium: the section is skipped');
      return { summary: { adapter: null, skipped: 'no WebGPU adapter' } };
    }
    const module = `/@fs${root}/tests/browser/gpu.page.mjs`;
    const out = {};
    let adapter = '';
    let software = found.fallback || SOFTWARE.test(found.words);
    const speed = (v, op, goal) => (software ? 'does not apply: software adapter' : target(v, op, goal));
    say(`\nGPU deformation on "${found.name}"${software ? ' (a software adapter: the speed targets do not apply)' : ''}`);
    say('GPU deformation (WebGPU)      points  blend   GPU pass ms  GPU frame ms  upload ms  CPU 1 ms  CPU all ms  maxDeviation');
    for (const c of cases) {
      const spec = { meshUrl: c.urls.mesh, cageUrl: c.urls.cage, poseUrl: c.urls.pose, blends: [0, 0.5], rounds: quick ? 3 : 10, limit: quick ? 4000 : undefined, workers: availableParallelism() };
      const r = await page.evaluate(
        async ([url, s]) => {
          const lib = await import(url);
          return lib.bench(s);
        },
        [module, spec],
      );
      adapter = r.adapter;
      software ||= SOFTWARE.test(r.adapter);
      out[c.id] = { adapter: r.adapter, points: r.points, rowLength: r.rowLength, gpuBytes: r.gpuBytes, rowBuffers: r.rowBuffers, uploadMs: r.uploadMs, workers: r.workers, blends: r.blends };
      for (const b of r.blends) {
        const t = c.id === 'horse' && b.blend === 0.5 ? `  (GPU pass target ≤ ${TARGETS.horseBlend05Ms[1]} ms: ${quick ? `not comparable: --quick deforms ${r.points} of the points` : speed(b.gpuMs, ...TARGETS.horseBlend05Ms)})` : '';
        say(
          `${c.id.padEnd(28)} ${String(r.points).padStart(7)}  ${b.blend.toFixed(1).padStart(5)}  ${b.gpuMs.toFixed(2).padStart(12)}  ${b.frameMs.toFixed(2).padStart(12)}  ${r.uploadMs.toFixed(0).padStart(9)}  ${b.cpu1Ms.toFixed(2).padStart(8)}  ${b.cpuAllMs.toFixed(2).padStart(10)}  ${b.maxDeviation.toExponential(2).padStart(12)} (≤ 1e-5: ${target(b.maxDeviation, ...TARGETS.maxDeviation)})${t}`,
        );
      }
    }
    say(`adapter: ${adapter}${software ? ' (a software adapter)' : ''}; GPU pass timed by ${Object.values(out)[0]?.blends[0]?.timer ?? '?'}`);
    if (!out.horse) say(`horse at blend 0.5: GPU pass target ≤ ${TARGETS.horseBlend05Ms[1]} ms: not measured (../shared/data/horse absent)`);
    say(`1 000 000 points at blend 0: target ≤ ${TARGETS.millionBlend0Ms[1]} ms: not measured here (its rows take 3.4 GB at the horse's row length)`);
    if (software) {
      say(`The adapter "${adapter}" is a software one (the GPU runs on these CPU cores): the speed targets are for a real GPU and do not apply to these figures, which only prove the path; maxDeviation's target applies on any adapter.`);
    }
    // The JSON's flat per-case fields (the issue's names), one entry per blend.
    const cases2 = Object.fromEntries(Object.entries(out).map(([id, v]) => [id, { ...v, cases: v.blends.map((b) => ({ name: `${id} blend ${b.blend}`, points: v.points, blend: b.blend, cpu1Ms: b.cpu1Ms, cpuAllMs: b.cpuAllMs, workers: v.workers, gpuMs: b.gpuMs, uploadMs: v.uploadMs, maxDeviation: b.maxDeviation })) }]));
    return { cases: cases2, summary: { adapter, software, speedTargetsApply: !software, targets: TARGETS, cases: Object.values(cases2).flatMap((v) => v.cases) } };
  } finally {
    await browser.close();
  }
}

// ---------------------------------------------------------------- standalone
if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const root = join(dirname(fileURLToPath(import.meta.url)), '..');
  const json = process.argv.includes('--json');
  const quick = process.argv.includes('--quick');
  const say = (s) => !json && process.stdout.write(`${s}\n`);
  const cases = benchCases(root, say);
  const vite = await startVite(root);
  const baseUrl = vite.url;
  try {
    const r = await benchBrowser({ root, quick, json, say, baseUrl, cases, serveCases: (c) => serveCases(c, cases) });
    if (json) process.stdout.write(`${JSON.stringify({ adapter: r.summary.adapter, software: r.summary.software, speedTargetsApply: r.summary.speedTargetsApply, cases: r.summary.cases ?? [], targets: TARGETS }, null, 2)}\n`);
  } finally {
    vite.close();
  }
}
