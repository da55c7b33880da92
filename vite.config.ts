// Vite serves and builds the demo pages in web/demo. Each page is one HTML file plus one entry
// module that imports the library through its public entry (web/src/index.ts), as a user would.
// The wasm core is loaded by web/pkg/somigliana_core.js through
// `new URL('somigliana_core_bg.wasm', import.meta.url)`, which vite serves in dev and emits as
// an asset in a build without plugins.
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const repo = dirname(fileURLToPath(import.meta.url));
const demo = resolve(repo, 'web/demo');

/** The demo pages: the name of the built chunk → its HTML file. Add a page here. */
const pages: Record<string, string> = {
  index: resolve(demo, 'index.html'), // the 3D editor (the page people see first)
  '2d': resolve(demo, '2d.html'), // the minimal 2D page
  teach: resolve(demo, 'teach.html'), // the 2D teaching tool
};

export default defineConfig({
  root: demo,
  // Sample meshes and cages: /models/... is /public/models/... of the repository.
  publicDir: resolve(repo, 'public'),
  server: {
    port: 5173,
    strictPort: false,
    // The pages import web/src and web/pkg, which lie outside `root`.
    fs: { allow: [repo] },
  },
  preview: { port: 4173, strictPort: false },
  // Pre-bundle every dependency the pages and the page tests (tests/browser/*.page.mjs, loaded
  // by dynamic import) use. Otherwise the first run on a fresh clone discovers some of them
  // while a page is open, re-optimizes, and the modules that page already imported fail to
  // load ("Failed to fetch dynamically imported module").
  optimizeDeps: {
    include: [
      'three',
      'three/webgpu',
      'three/examples/jsm/controls/OrbitControls.js',
      'three/examples/jsm/controls/TransformControls.js',
      'three/examples/jsm/exporters/GLTFExporter.js',
      'three/examples/jsm/loaders/GLTFLoader.js',
      'three/examples/jsm/loaders/PLYLoader.js',
      'three/examples/jsm/loaders/STLLoader.js',
      'three/examples/jsm/utils/BufferGeometryUtils.js',
      'lil-gui',
      'katex',
    ],
  },
  build: {
    outDir: resolve(repo, 'dist-demo'),
    emptyOutDir: true,
    target: 'es2022',
    rolldownOptions: { input: pages },
  },
});
