// The live simulator embedded in a lesson: the simulator page in an iframe (same origin,
// `index.html?<state>&embed=1&controls=1`), created at the lesson's first setup with that setup's
// state in its link (so its first run is that state's), and set to each later setup's state
// through its window.wheelrail.setState. A setup's state is partial: the rest is the defaults
// (www/state.js), so a setup means the same whatever the student changed in between.
import { normalize, toQuery } from './state.js';

export class LessonSimulator {
  /** `host`: the element the iframe goes in. */
  constructor(host) {
    this.host = host;
    this.frame = null;
    this.full = null; // the link to the whole simulator page
    this.loading = null; // a promise of the frame's window.wheelrail, once ready
    this.onMessage = (ev) => {
      if (!this.frame || ev.source !== this.frame.contentWindow || !ev.data || ev.data.type !== 'wheelrail:height') return;
      this.frame.style.height = `${Math.min(Math.max(ev.data.height, 200), 4000)}px`;
    };
  }

  /** Puts the simulator in `state` and runs it; resolves to the run's summary. */
  async show(state) {
    const full = { ...normalize(state), embed: true };
    this.link(full);
    if (!this.frame) return this.create(full);
    const api = await this.loading;
    return api.setState(full);
  }

  async create(full) {
    window.addEventListener('message', this.onMessage);
    this.frame = document.createElement('iframe');
    this.frame.title = 'The live simulator';
    this.frame.className = 'simulator-frame';
    this.frame.src = `index.html${toQuery(full)}&controls=1`;
    this.host.hidden = false;
    this.host.append(this.frame);
    this.loading = this.api();
    const api = await this.loading;
    // its link's study is its first run: shown (null if it failed), then refined if adaptive
    const [shown, refined] = await Promise.all([api.firstRun, api.firstRefined]);
    if (!shown) throw new Error(this.said());
    return refined || shown;
  }

  /** What the simulator says went wrong: its error, else its status line. */
  said() {
    const doc = this.frame.contentDocument;
    const error = doc && doc.getElementById('error');
    if (error && !error.hidden && error.textContent.trim()) return error.textContent.trim();
    const status = doc && doc.getElementById('status');
    return status ? status.textContent.trim() : 'the simulator did not run';
  }

  /** A link to the same state in the whole simulator page, with every control (until the embedded
   *  one shows its controls, the way to try other settings). */
  link(full) {
    if (!this.full) {
      this.full = document.createElement('a');
      this.full.target = '_blank';
      this.full.textContent = 'Open this in the whole simulator, with every control (a new tab)';
      const p = document.createElement('p');
      p.className = 'open-full';
      p.append(this.full);
      this.host.append(p);
    }
    this.full.href = `index.html${toQuery({ ...full, embed: false })}`;
  }

  /** The frame's window.wheelrail once it is ready. */
  async api() {
    const frame = this.frame;
    await new Promise((resolve) => frame.addEventListener('load', resolve, { once: true }));
    for (let k = 0; !(frame.contentWindow && frame.contentWindow.wheelrail); k++) {
      if (k > 600) throw new Error('the simulator did not start');
      await new Promise((r) => setTimeout(r, 50));
    }
    const api = frame.contentWindow.wheelrail;
    await api.ready;
    return api;
  }

  /** The simulator's view state now (null before the first setup). */
  state() {
    return this.frame && this.frame.contentWindow && this.frame.contentWindow.wheelrail ? this.frame.contentWindow.wheelrail.getState() : null;
  }

  remove() {
    window.removeEventListener('message', this.onMessage);
    if (this.frame) this.frame.remove();
    this.frame = null;
    this.loading = null;
  }
}
