// The stylesheet of KaTeX, imported for its side effect (vite bundles it).
declare module 'katex/dist/katex.min.css';
