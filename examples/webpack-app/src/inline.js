// inline.html: 'somigliana/inline' embeds the wasm core (base64) and instantiates it on import,
// so this page needs no init() and fetches no .wasm file.
import { Cage, SomiglianaDeformer2D } from 'somigliana/inline';
import { deformGrid, publish } from './deform.js';

publish('somigliana/inline', async () => deformGrid({ Cage, SomiglianaDeformer2D }));
