// A reader for the PLY files nrg writes (structure.ply, samples.ply): ASCII and binary, little
// and big endian, any scalar or list properties (Greg Turk's PLY format description).

const TYPES = {
  char: ['getInt8', 1], int8: ['getInt8', 1],
  uchar: ['getUint8', 1], uint8: ['getUint8', 1],
  short: ['getInt16', 2], int16: ['getInt16', 2],
  ushort: ['getUint16', 2], uint16: ['getUint16', 2],
  int: ['getInt32', 4], int32: ['getInt32', 4],
  uint: ['getUint32', 4], uint32: ['getUint32', 4],
  float: ['getFloat32', 4], float32: ['getFloat32', 4],
  double: ['getFloat64', 8], float64: ['getFloat64', 8],
};

function typeOf(name, line) {
  const t = TYPES[name];
  if (!t) throw new Error(`PLY: unknown property type '${name}' in '${line}'`);
  return t;
}

/**
 * Parses PLY bytes. Returns { format, elements }, where elements maps each element name to
 * { count, properties }, a scalar property is a Float64Array of `count` values, and a list
 * property is { offsets: Int32Array(count + 1), values: Float64Array }.
 */
export function parsePly(bytes) {
  const headerEnd = findHeaderEnd(bytes);
  const header = new TextDecoder('latin1').decode(bytes.subarray(0, headerEnd));
  const lines = header.split(/\r?\n/).map((l) => l.trim()).filter((l) => l.length > 0);
  if (lines[0] !== 'ply') throw new Error('PLY: the file does not start with "ply"');
  let format = null;
  const elements = [];
  for (const line of lines.slice(1)) {
    const t = line.split(/\s+/);
    if (t[0] === 'format') {
      format = t[1];
    } else if (t[0] === 'element') {
      const count = Number(t[2]);
      if (!Number.isInteger(count) || count < 0) throw new Error(`PLY: bad element count in '${line}'`);
      elements.push({ name: t[1], count, props: [] });
    } else if (t[0] === 'property') {
      const e = elements[elements.length - 1];
      if (!e) throw new Error(`PLY: property before any element: '${line}'`);
      if (t[1] === 'list') e.props.push({ name: t[4], list: true, count: typeOf(t[2], line), item: typeOf(t[3], line) });
      else e.props.push({ name: t[2], list: false, item: typeOf(t[1], line) });
    } else if (t[0] !== 'comment' && t[0] !== 'obj_info' && t[0] !== 'end_header') {
      throw new Error(`PLY: unexpected header line '${line}'`);
    }
  }
  if (!['ascii', 'binary_little_endian', 'binary_big_endian'].includes(format)) {
    throw new Error(`PLY: unsupported format '${format}'`);
  }
  const body = bytes.subarray(headerEnd);
  const read = format === 'ascii' ? asciiReader(body) : binaryReader(body, format === 'binary_little_endian');
  const out = {};
  for (const e of elements) {
    const properties = {};
    const lists = {};
    for (const p of e.props) {
      if (p.list) lists[p.name] = { offsets: new Int32Array(e.count + 1), values: [] };
      else properties[p.name] = new Float64Array(e.count);
    }
    for (let r = 0; r < e.count; ++r) {
      for (const p of e.props) {
        if (p.list) {
          const l = lists[p.name];
          const n = read(p.count);
          for (let k = 0; k < n; ++k) l.values.push(read(p.item));
          l.offsets[r + 1] = l.values.length;
        } else {
          properties[p.name][r] = read(p.item);
        }
      }
    }
    for (const [name, l] of Object.entries(lists)) properties[name] = { offsets: l.offsets, values: Float64Array.from(l.values) };
    out[e.name] = { count: e.count, properties };
  }
  return { format, elements: out };
}

function findHeaderEnd(bytes) {
  const key = 'end_header';
  const limit = Math.min(bytes.length, 1 << 16);
  for (let i = 0; i + key.length <= limit; ++i) {
    let match = i > 0 && bytes[i - 1] === 10;  // at the start of a line
    for (let k = 0; k < key.length && match; ++k) match = bytes[i + k] === key.charCodeAt(k);
    if (!match) continue;
    let j = i + key.length;
    if (bytes[j] === 13) ++j;
    if (bytes[j] !== 10) throw new Error('PLY: end_header is not followed by a line break');
    return j + 1;
  }
  throw new Error('PLY: no end_header in the first 64 KiB');
}

function binaryReader(body, little) {
  const view = new DataView(body.buffer, body.byteOffset, body.byteLength);
  let pos = 0;
  return ([getter, size]) => {
    if (pos + size > view.byteLength) throw new Error('PLY: the file ends inside its data');
    const v = view[getter](pos, little);
    pos += size;
    return v;
  };
}

function asciiReader(body) {
  const tokens = new TextDecoder('latin1').decode(body).split(/\s+/).filter((s) => s.length > 0);
  let i = 0;
  return () => {
    if (i >= tokens.length) throw new Error('PLY: the file ends inside its data');
    const v = Number(tokens[i++]);
    if (Number.isNaN(v)) throw new Error(`PLY: '${tokens[i - 1]}' is not a number`);
    return v;
  };
}
