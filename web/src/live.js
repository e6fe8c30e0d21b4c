// The one WebSocket to /ws: subscriptions per job, binary pose frames decoded, reconnects and resubscribes.
import { decodePoseFrame } from './pose_frame.js';

export class Live {
  constructor(onStatus) {
    this.onStatus = onStatus;
    this.handlers = new Map(); // job id -> {onMessage, onFrame, rate_hz}
    this.socket = null;
    this.connect();
    setInterval(() => this.send({ type: 'ping' }), 10000);
  }

  connect() {
    const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
    const socket = new WebSocket(url);
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    socket.onopen = () => {
      this.onStatus('connected');
      for (const [job, h] of this.handlers) this.send({ type: 'subscribe', job, rate_hz: h.rate_hz });
    };
    socket.onclose = () => {
      this.onStatus('disconnected: reconnecting');
      setTimeout(() => this.connect(), 1000);
    };
    socket.onmessage = (event) => this.dispatch(event.data);
  }

  send(message) {
    if (this.socket.readyState === WebSocket.OPEN) this.socket.send(JSON.stringify(message));
  }

  dispatch(data) {
    if (data instanceof ArrayBuffer) {
      const frame = decodePoseFrame(data);
      if (frame) this.handlers.get(frame.job)?.onFrame?.(frame);
      return;
    }
    const message = JSON.parse(data);
    if (message.type === 'pong') return;
    if (message.type === 'error') {
      this.onStatus(`server: ${message.error.message}`);
      return;
    }
    this.handlers.get(message.job)?.onMessage?.(message);
  }

  subscribe(job, { onMessage, onFrame, rate_hz = 60 }) {
    this.handlers.set(job, { onMessage, onFrame, rate_hz });
    this.send({ type: 'subscribe', job, rate_hz });
    return () => {
      this.handlers.delete(job);
      this.send({ type: 'unsubscribe', job });
    };
  }
}
