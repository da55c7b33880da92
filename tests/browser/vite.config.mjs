// The demo server for the page tests: the repository's vite config without HMR, so that a
// source file saved during a run does not reload the page under test.
import { mergeConfig } from 'vite';
import base from '../../vite.config.ts';

export default mergeConfig(base, { server: { hmr: false } });
