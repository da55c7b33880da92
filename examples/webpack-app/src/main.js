// index.html: the main entry. `init()` fetches the .wasm that webpack 5 emitted as an asset
// from the bindings' `new URL('somigliana_core_bg.wasm', import.meta.url)` (no loader, no plugin).
import { init, Cage, SomiglianaDeformer2D } from 'somigliana';
import { deformGrid, publish } from './deform.js';

publish('somigliana', async () => {
  await init();
  return deformGrid({ Cage, SomiglianaDeformer2D });
});
