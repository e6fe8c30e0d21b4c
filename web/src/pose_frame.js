// Decoder of the WebSocket's binary pose frame (docs/api.md, little-endian, 44 + 8n bytes).

export const POSE_MAGIC = 0x464d4e4e;

export function decodePoseFrame(buffer) {
  const view = new DataView(buffer);
  if (buffer.byteLength < 20 || view.getUint32(0, true) !== POSE_MAGIC || view.getUint16(4, true) !== 1) return null;
  const n = view.getUint16(6, true);
  if (buffer.byteLength < 44 + 8 * n) return null;
  const floats = (offset, count) => Array.from({ length: count }, (_, i) => view.getFloat32(offset + 4 * i, true));
  const E_d = view.getFloat32(24 + 8 * n, true);
  return {
    job: view.getUint32(8, true),
    index: view.getUint32(12, true),
    t: view.getFloat32(16, true),
    q: floats(20, n),
    theta: floats(20 + 4 * n, n),
    E: view.getFloat32(20 + 8 * n, true),
    E_d: Number.isNaN(E_d) ? null : E_d,
    tcp: floats(28 + 8 * n, 3),
    F_z: view.getFloat32(40 + 8 * n, true),
  };
}
