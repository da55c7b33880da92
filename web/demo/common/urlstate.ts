// A page's state in its URL (`#state=…`, base64url of JSON) and in localStorage: what the editor
// and the teaching tool share. Each page's state.ts defines its own fields and validation.

/** UTF-8 text as base64url (safe in a URL fragment as is). */
export function base64url(text: string): string {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

/** The text of `base64url`; throws on garbage. */
export function unbase64url(s: string): string {
  const bin = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

/** The state carried by the page's URL (`#state=…`), or null. */
export function stateFromUrl(): string | null {
  const m = /(?:^#|&)state=([A-Za-z0-9_-]+)/.exec(location.hash);
  return m ? m[1] : null;
}

/** This page's URL carrying an encoded state. */
export function urlWithState(encoded: string): string {
  return `${location.origin}${location.pathname}#state=${encoded}`;
}

/** Keeps an encoded state under `key`; storage full or disabled is fine (the URL still carries it). */
export function saveText(key: string, text: string): void {
  try {
    localStorage.setItem(key, text);
  } catch {
    // storage full or disabled: the URL still carries the state
  }
}

/** The text kept under `key`, or null. */
export function loadText(key: string): string | null {
  try {
    return localStorage.getItem(key);
  } catch {
    return null;
  }
}
