// The timeline's dock under the view: play / pause, the lane of key markers (dragged in time; a
// double-click on the lane keys the chosen pose there, snapped to a frame) over the scrubber,
// the clock and the side-by-side legend. The actions are the Animation's (timeline.ts).
import { showError } from './page.ts';
import type { Animation } from './timeline.ts';

export class TimelineDock {
  readonly el: HTMLDivElement;
  private readonly track: HTMLDivElement;
  private readonly scrub: HTMLInputElement;
  private readonly playButton: HTMLButtonElement;
  private readonly clock: HTMLSpanElement;
  readonly legend: HTMLSpanElement;
  /** The seconds the lane's width spans. */
  private keyScale = 1;

  constructor(private readonly a: Animation) {
    this.el = document.createElement('div');
    this.el.id = 'timeline';
    this.el.className = 'panel';
    this.el.innerHTML = `<button id="timeline-play" type="button" aria-label="play">▶</button>
      <div id="timeline-lane"><div id="timeline-keys"></div><input id="timeline-scrub" type="range" min="0" max="1" step="any" value="0" aria-label="time" /></div>
      <span id="timeline-clock">0.00 s</span><span id="timeline-legend"></span>`;
    // In the page's dock under the notices and the status line when it has one (the layout stacks them).
    (document.getElementById('dock') ?? document.body).append(this.el);
    const q = <T extends HTMLElement>(id: string): T => this.el.querySelector(`#${id}`) as T;
    this.playButton = q('timeline-play');
    this.track = q('timeline-keys');
    this.scrub = q('timeline-scrub');
    this.clock = q('timeline-clock');
    this.legend = q('timeline-legend');
    this.playButton.addEventListener('click', () => (a.playing ? a.pause() : a.play()));
    this.scrub.addEventListener('input', () => a.seek(Number(this.scrub.value)));
    this.track.title = 'double-click to key the chosen pose at that time';
    this.track.addEventListener('dblclick', (ev) => this.keyFromLane(ev));
    this.el.hidden = true;
  }

  showPlaying(on: boolean): void {
    this.playButton.textContent = on ? '❚❚' : '▶';
    this.playButton.setAttribute('aria-label', on ? 'pause' : 'play');
  }

  drawClock(shown: number): void {
    const lib = this.a.library;
    const [a, b] = lib?.span ?? [0, 0];
    this.scrub.min = String(a);
    this.scrub.max = String(Math.max(b, a + 1e-6));
    this.scrub.step = String(1 / (lib?.fps ?? 30));
    this.scrub.value = String(shown);
    this.clock.textContent = `${shown.toFixed(2)} s / ${b.toFixed(2)} s`;
  }

  /** The key markers, draggable in time along the lane. */
  draw(): void {
    const lib = this.a.library;
    this.el.hidden = !lib || (lib.poses.length === 0 && lib.keys.length === 0);
    this.track.replaceChildren();
    if (!lib) return;
    const [a, b] = lib.span;
    // The lane shows at least 1 s, and a little past the last key so that it can be dragged later.
    const end = Math.max(a + 1, b * 1.25);
    this.keyScale = end;
    lib.keys.forEach((k, i) => {
      const m = document.createElement('button');
      m.type = 'button';
      m.className = 'timeline-key';
      m.style.left = `${(k.time / end) * 100}%`;
      m.title = `${k.pose} at ${k.time.toFixed(2)} s (drag to move)`;
      m.textContent = k.pose;
      m.addEventListener('pointerdown', (ev) => this.dragKey(ev, i, m));
      this.track.append(m);
    });
    // The scrubber covers the keys' span within the lane.
    this.scrub.style.marginLeft = `${(a / end) * 100}%`;
    this.scrub.style.width = `${(Math.max(b - a, 1e-6) / end) * 100}%`;
    this.drawClock(this.a.time);
  }

  /** The lane's time under the pointer (seconds, ≥ 0). */
  private timeAt(clientX: number, rect: DOMRect): number {
    return Math.max(0, ((clientX - rect.left) / rect.width) * this.keyScale);
  }

  private dragKey(ev: PointerEvent, i: number, m: HTMLElement): void {
    ev.preventDefault();
    m.setPointerCapture(ev.pointerId);
    const rect = this.track.getBoundingClientRect();
    const lib = this.a.library!;
    const move = (e: PointerEvent): void => {
      const set = lib.moveKey(i, Math.round(this.timeAt(e.clientX, rect) * 100) / 100);
      m.style.left = `${(set / this.keyScale) * 100}%`;
      m.title = `${lib.keys[i].pose} at ${set.toFixed(2)} s (drag to move)`;
    };
    const up = (): void => {
      m.removeEventListener('pointermove', move);
      m.removeEventListener('pointerup', up);
      this.a.changed();
      this.a.seek(this.a.time);
    };
    m.addEventListener('pointermove', move);
    m.addEventListener('pointerup', up);
  }

  /** A double-click on the lane (not on a key) keys the chosen pose at the frame nearest the pointer. */
  private keyFromLane(ev: MouseEvent): void {
    const lib = this.a.library;
    if (!lib || (ev.target as HTMLElement).closest('.timeline-key')) return;
    const t = Math.round(this.timeAt(ev.clientX, this.track.getBoundingClientRect()) * lib.fps) / lib.fps;
    try {
      this.a.keyPose(this.a.choice.pose, t, true);
    } catch (e) {
      showError(e);
    }
  }
}
