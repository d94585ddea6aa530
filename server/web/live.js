// The one event stream of this tab: GET /api/events (Server-Sent Events). On every (re)connect
// the page refetches what it shows, so nothing missed while disconnected stays stale. The
// browser reconnects by itself after a dropped connection (the server says retry: 2000); when
// the stream is refused (closed for good, e.g. 401 before login) we reopen it ourselves.

let source = null;
let retryTimer = 0;

export function connect({onOpen, onEvent, onState}) {
  if (source) return;
  const open = () => {
    source = new EventSource('/api/events');
    source.onopen = () => {
      onState('live');
      onOpen();
    };
    source.onerror = () => {
      if (source.readyState === EventSource.CLOSED) {
        source = null;
        onState('offline');
        clearTimeout(retryTimer);
        retryTimer = setTimeout(open, 3000);
      } else {
        onState('reconnecting');
      }
    };
    for (const type of ['job', 'progress', 'machine'])
      source.addEventListener(type, (e) => onEvent(type, JSON.parse(e.data)));
  };
  open();
}

export function disconnect() {
  clearTimeout(retryTimer);
  if (source) source.close();
  source = null;
}
