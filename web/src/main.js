// Entry point of the bundle that `tetrabot view` inlines into a page: finds
// the viewer's element and its replays (JSON in <script type="application/json"
// class="tetrabot-replay" data-for="ID">), and exposes the state for tests as
// window.tetrabotViewer = {ready, error, frameCount, currentFrame, seek(i), ...}.
// With "video" in the page's query (page.html?video) it starts in video mode
// (no controls, a fixed camera, drawn only by seekTime): what
// `tetrabot view --video` captures.
import { ReplayError, decodeReplay } from './replay.js';
import { Viewer, showError } from './viewer.js';

function start() {
  const container = document.querySelector('[data-tetrabot-viewer]');
  if (!container) return;
  const state = { ready: false, error: null };
  window.tetrabotViewer = state;
  const fail = (message) => {
    state.error = message;
    showError(container, message);
    console.warn(`tetrabot viewer: ${message}`);
  };
  let replays;
  try {
    const blocks = document.querySelectorAll(`script.tetrabot-replay[data-for="${container.id}"]`);
    if (blocks.length === 0) throw new ReplayError('the page holds no replay.');
    replays = Array.from(blocks, (b, i) => decodeReplay(JSON.parse(b.textContent), blocks.length > 1 ? `replay ${i + 1}` : ''));
  } catch (e) {
    fail(e instanceof ReplayError ? e.message : `the replay data is damaged (${e.message}).`);
    return;
  }
  try {
    window.tetrabotViewer = new Viewer(container, replays, { video: new URLSearchParams(window.location.search).has('video') }).api();
  } catch (e) {
    fail(`the 3D view could not start (${e.message}); this browser may lack WebGL.`);
  }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
