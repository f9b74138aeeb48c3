// The studio's API client: every request carries the run's token (docs/studio.md).
const token = document.querySelector('meta[name="vishist-token"]').content;
// This tab's id: the server's latest-wins slots are per client, so one tab's edit never supersedes another's.
const client = crypto.randomUUID();

export function tokenParam() {
  return 'token=' + encodeURIComponent(token);
}

// POST a JSON body; resolves to the Response (the caller reads json(), blob() or arrayBuffer()).
// A 409 "superseded" answer resolves to null: a newer request of the same kind is on its way.
export async function post(path, body, options = {}) {
  const res = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', 'X-Vishist-Token': token, 'X-Vishist-Client': client },
    body: JSON.stringify(body),
    signal: options.signal,
  });
  if (res.status === 409) {
    const answer = await res.json();
    if (answer.status === 'superseded') return null;
    throw new Error(answer.error);
  }
  if (!res.ok) {
    let message = `HTTP ${res.status}`;
    try { message = (await res.json()).error || message; } catch (e) { /* a body that is not JSON */ }
    throw new Error(message);
  }
  return res;
}

export async function get(path) {
  const res = await fetch(path, { headers: { 'X-Vishist-Token': token } });
  if (!res.ok) throw new Error((await res.json()).error || `HTTP ${res.status}`);
  return res;
}

// The events of a search job (server-sent events; EventSource cannot send headers, so the token is in the URL).
export function searchEvents(job) {
  return new EventSource(`/api/optimize/events?job=${job}&${tokenParam()}`);
}

// Runs `task` whenever `request()` is called, at most one at a time: a call while one runs marks the state dirty,
// and the latest state is sent when the running one ends (the latest edit wins; stale ones are never sent).
export function latestWins(task) {
  let running = false, pending = false;
  async function loop() {
    running = true;
    while (pending) {
      pending = false;
      try { await task(); } catch (e) { console.error(e); }
    }
    running = false;
  }
  return function request() {
    pending = true;
    if (!running) loop();
  };
}
