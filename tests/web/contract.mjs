// The API contract: real requests against a running `cleanmap serve`, every answer checked
// against the OpenAPI description (api/openapi.yaml). Each answer's status must be documented for
// its operation, its Content-Type must be one of the documented media types, and a JSON body must
// validate against the documented schema (problem+json bodies also against the Problem schema).
// Every operation must be exercised with a 2xx. api_contract_test.cc starts the server with
// operator, robot and viewer tokens and runs this; it also runs by hand against any server:
//
//   CLEANMAP_URL=http://127.0.0.1:8080 CLEANMAP_OPERATOR_TOKEN=... CLEANMAP_ROBOT_TOKEN=...
//   CLEANMAP_VIEWER_TOKEN=... node tests/web/contract.mjs [api/openapi.yaml]
//
// (or --url, --operator-token, --robot-token, --viewer-token, --data DIR; CLEANMAP_SCOPED_TOKEN or
// --scoped-token: an operator token scoped to another site, for the 403s of scopes, optional;
// CLEANMAP_DATA_DIR or --data: ../shared/data, for the point clouds). Every site and mission
// it creates carries a fresh run id, so it can run again on the same database. One line per
// request, then the coverage and a summary; exit status 1 on any failure.
import { Validator } from '@seriousme/openapi-schema-validator';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import YAML from 'yaml';
import ICAL from 'ical.js';
import http from 'node:http';
import zlib from 'node:zlib';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const ROLES = ['robot', 'operator', 'viewer'];
const READERS = ['operator', 'viewer'];
const EVERYONE = ROLES;
// Over every route's default body limit (4 MiB JSON, 32 MiB frames): the server must refuse it
// from Content-Length alone, so the body is never sent.
const OVERSIZE_BYTES = 64 * 1024 * 1024 + 1;
const SPEC_ID = 'https://cleanmap.invalid/openapi.yaml';

function parseArguments(argv) {
  const options = {};
  const positional = [];
  const names = { '--url': 'url', '--operator-token': 'operator', '--robot-token': 'robot',
    '--viewer-token': 'viewer', '--scoped-token': 'scoped', '--data': 'data' };
  for (let k = 0; k < argv.length; ++k) {
    const [flag, inline] = argv[k].split(/=(.*)/s, 2);
    if (names[flag]) {
      options[names[flag]] = inline ?? argv[++k];
    } else if (flag.startsWith('--')) {
      throw new Error(`unknown option ${flag}`);
    } else {
      positional.push(argv[k]);
    }
  }
  const here = (relative) => fileURLToPath(new URL(relative, import.meta.url));
  const env = process.env;
  const config = {
    url: (options.url ?? env.CLEANMAP_URL ?? '').replace(/\/$/, ''),
    tokens: {
      operator: options.operator ?? env.CLEANMAP_OPERATOR_TOKEN,
      robot: options.robot ?? env.CLEANMAP_ROBOT_TOKEN,
      viewer: options.viewer ?? env.CLEANMAP_VIEWER_TOKEN,
      // Optional: an operator token scoped to a site this script never creates.
      scoped: options.scoped ?? env.CLEANMAP_SCOPED_TOKEN,
      bogus: 'cm_not-a-token-anyone-was-given',
    },
    spec: positional[0] ?? env.CLEANMAP_OPENAPI ?? here('../../api/openapi.yaml'),
    data: options.data ?? env.CLEANMAP_DATA_DIR ?? here('../../../shared/data'),
  };
  const missing = ['url', ...ROLES].filter((k) => !(k === 'url' ? config.url : config.tokens[k]));
  if (missing.length) {
    throw new Error(`missing ${missing.join(', ')} (see the header of contract.mjs)`);
  }
  return config;
}

// ------------------------------------------------------------------------------ test images

const CRC_TABLE = Uint32Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});

function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function pngChunk(type, data) {
  const head = Buffer.alloc(8);
  head.writeUInt32BE(data.length, 0);
  head.write(type, 4, 'latin1');
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(Buffer.concat([head.subarray(4), data])), 0);
  return Buffer.concat([head, data, crc]);
}

// `pixels` holds the rows back to back (16-bit samples big-endian, as PNG stores them).
function encodePng(width, height, bitDepth, colorType, pixels) {
  const stride = pixels.length / height;
  const raw = Buffer.alloc((stride + 1) * height);
  for (let v = 0; v < height; ++v) {
    pixels.copy(raw, v * (stride + 1) + 1, v * stride, (v + 1) * stride);
  }
  const header = Buffer.alloc(13);
  header.writeUInt32BE(width, 0);
  header.writeUInt32BE(height, 4);
  header.set([bitDepth, colorType, 0, 0, 0], 8);
  const signature = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  return Buffer.concat([signature, pngChunk('IHDR', header), pngChunk('IDAT', zlib.deflateSync(raw)),
    pngChunk('IEND', Buffer.alloc(0))]);
}

function hash2(a, b) {
  let h = Math.imul(a, 0x9e3779b1) ^ Math.imul(b + 0x632be59b, 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 15), 0xc2b2ae35);
  return (h ^ (h >>> 13)) >>> 0;
}

// The floor colour at robot-frame (x, y): light tiles with grout, per-tile shade, speckle, and a
// coffee spill ahead, as the simulator's standard scene has them.
function floorColour(x, y) {
  const spill = [[1.10, 0.20, 0.07], [1.18, 0.25, 0.06], [1.05, 0.28, 0.05]];
  if (spill.some(([sx, sy, r]) => Math.hypot(x - sx, y - sy) < r)) return [105, 68, 32];
  const ti = Math.floor(x / 0.3), tj = Math.floor(y / 0.3);
  if (x - ti * 0.3 < 0.006 || y - tj * 0.3 < 0.006) return [128, 122, 115];
  const speckle = hash2(Math.floor(x / 0.003), Math.floor(y / 0.003)) % 25;
  const shade = (hash2(ti, tj) % 17) - 8 + speckle - 12;
  return [205 + shade, 195 + shade, 175 + shade];
}

// Where the ray from the camera at `origin` along `d` enters the box (0 when it misses).
function boxHit(origin, d, lo, hi) {
  let near = 0, far = Infinity;
  for (let a = 0; a < 3; ++a) {
    if (Math.abs(d[a]) < 1e-12) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return 0;
      continue;
    }
    const t0 = (lo[a] - origin[a]) / d[a], t1 = (hi[a] - origin[a]) / d[a];
    near = Math.max(near, Math.min(t0, t1));
    far = Math.min(far, Math.max(t0, t1));
  }
  return near <= far ? near : 0;
}

// One floor RGB-D frame as the server's default camera sees it (640 x 480, fx = fy = 525, 0.55 m
// up at the robot's front, pitched 50 degrees down): a flat tiled floor with a spill and a 6 cm
// box. Depth is the optical-axis distance in millimetres, registered to colour.
function renderFloorFrame() {
  const width = 640, height = 480, fx = 525, cx = 319.5, cy = 239.5;
  const pitch = (50 * Math.PI) / 180, origin = [0.3, 0, 0.55];
  const color = Buffer.alloc(width * height * 3), depth = Buffer.alloc(width * height * 2);
  for (let v = 0; v < height; ++v) {
    for (let u = 0; u < width; ++u) {
      // The optical ray (x right, y down, z forward, z = 1) in the robot frame (x ahead, z up).
      const bx = 1, by = -(u - cx) / fx, bz = -(v - cy) / fx;
      const c = Math.cos(pitch), s = Math.sin(pitch);
      const d = [c * bx + s * bz, by, -s * bx + c * bz];
      const floor = d[2] < -1e-6 ? -origin[2] / d[2] : 0;
      const box = boxHit(origin, d, [0.7, 0.15, 0], [0.82, 0.27, 0.06]);
      const t = box > 0 && (floor === 0 || box < floor) ? box : floor;
      if (t <= 0 || t > 4.5) continue;  // no return: depth 0
      const light = 0.85 + (0.25 * v) / height;
      const rgb = t === box ? [55, 85, 160] : floorColour(origin[0] + t * d[0], t * d[1]);
      const at = v * width + u;
      for (let k = 0; k < 3; ++k) color[at * 3 + k] = Math.min(255, Math.round(rgb[k] * light));
      depth.writeUInt16BE(Math.round(t * 1000), at * 2);  // t is the optical depth: the ray's z is 1
    }
  }
  return {
    color: encodePng(width, height, 8, 2, color),  // 8-bit RGB
    depth: encodePng(width, height, 16, 0, depth),  // 16-bit grey
  };
}

function multipart(parts) {
  const boundary = `contract-${Math.random().toString(36).slice(2)}`;
  const chunks = [];
  for (const p of parts) {
    const file = p.filename ? `; filename="${p.filename}"` : '';
    const head = `--${boundary}\r\nContent-Disposition: form-data; name="${p.name}"${file}\r\n` +
      `Content-Type: ${p.type}\r\n\r\n`;
    chunks.push(Buffer.from(head), Buffer.from(p.data), Buffer.from('\r\n'));
  }
  chunks.push(Buffer.from(`--${boundary}--\r\n`));
  return { body: Buffer.concat(chunks), type: `multipart/form-data; boundary=${boundary}` };
}

// A 2D scan from a robot at (5, 5) facing +x: a person (two legs 0.22 m apart) walking across
// 2.5 m ahead, a wall 6 m ahead; scan k of a 10 Hz sequence.
function walkingScan(k, t0) {
  const px = 2.5, py = -0.5 + 0.1 * k, increment = 0.00613592;
  const ranges = [];
  for (let b = 0; b < 512; ++b) {
    const a = -Math.PI / 2 + b * increment, dx = Math.cos(a), dy = Math.sin(a);
    let best = dx > 1e-6 ? 6 / dx : 1e9;
    for (const ly of [py - 0.11, py + 0.11]) {
      const bb = -(px * dx + ly * dy), c = px * px + ly * ly - 0.07 * 0.07, disc = bb * bb - c;
      if (disc >= 0 && -bb - Math.sqrt(disc) > 0) best = Math.min(best, -bb - Math.sqrt(disc));
    }
    ranges.push(best <= 11 ? best : null);
  }
  return {
    t: t0 + 0.1 * k, pose: { x: 5, y: 5, yaw: 0 },
    angle_min: -Math.PI / 2, angle_increment: increment, range_min: 0.02, range_max: 11, ranges,
  };
}

// ------------------------------------------------------------------------------------ HTTP

// node:http rather than fetch: fetch adds a Content-Type to every string body and cannot send a
// Content-Length without the body, which the missing-type and oversize cases need.
function send(baseUrl, { method, path, token, body, type, headers = {}, declaredLength }) {
  const url = new URL(baseUrl + path);
  const head = { ...headers };
  if (token) head.Authorization = `Bearer ${token}`;
  if (type) head['Content-Type'] = type;
  if (declaredLength !== undefined) head['Content-Length'] = String(declaredLength);
  else if (body !== undefined) head['Content-Length'] = String(Buffer.byteLength(body));
  return new Promise((resolve, reject) => {
    // A fresh connection per request: a kept-alive one the server closes as idle could swallow
    // the next request.
    const request = http.request(url, { method, headers: head, agent: false }, (response) => {
      const chunks = [];
      response.on('data', (c) => chunks.push(c));
      response.on('end', () => {
        const { statusCode: status, headers: answerHeaders } = response;
        resolve({ status, headers: answerHeaders, body: Buffer.concat(chunks) });
        request.destroy();
      });
      response.on('error', reject);
    });
    request.setTimeout(120000, () => request.destroy(new Error('no answer within 120 s')));
    request.on('error', reject);
    if (declaredLength !== undefined) {
      request.flushHeaders();  // and wait: the answer must come from the head alone
      const giveUp = () => request.destroy(new Error('no answer to the head alone within 10 s'));
      setTimeout(giveUp, 10000).unref();
    } else {
      request.end(body);
    }
  });
}

// ---------------------------------------------------------------------------- the contract

const escapePointer = (token) => String(token).replace(/~/g, '~0').replace(/\//g, '~1');
const showPointer = (pointer) => `#/${pointer.map(escapePointer).join('/')}`;

// "#/components/responses/Problem" as tokens.
function refPointer(ref) {
  if (!ref.startsWith('#/')) throw new Error(`only local $refs are supported, not ${ref}`);
  const unescape = (t) => decodeURIComponent(t).replace(/~1/g, '/').replace(/~0/g, '~');
  return ref.slice(2).split('/').map(unescape);
}

function mediaTypeOf(contentType) {
  return (contentType ?? '').split(';')[0].trim().toLowerCase();
}

function mediaMatches(documented, actual) {
  const [type, subtype] = mediaTypeOf(documented).split('/');
  const [actualType, actualSubtype] = actual.split('/');
  return (type === '*' || type === actualType) && (subtype === '*' || subtype === actualSubtype);
}

const isJson = (media) => media === 'application/json' || media.endsWith('+json');

function describeErrors(errors) {
  return (errors ?? []).slice(0, 8).map((e) => {
    const params = Object.entries(e.params ?? {}).map(([k, v]) => `${k}: ${JSON.stringify(v)}`)
      .join(', ');
    const shown = params.length > 160 ? `${params.slice(0, 160)}...` : params;
    return `${e.instancePath || '(body)'} ${e.message}${shown ? ` (${shown})` : ''}`;
  }).concat(errors?.length > 8 ? [`... ${errors.length - 8} more`] : []);
}

// A text/calendar body read by a real iCalendar parser (ical.js, Mozilla's): RFC 5545 wants at
// least one component, and a calendar application needs each one's UID, DTSTAMP, SEQUENCE and
// LAST-MODIFIED to take a re-plan as an update of the same events.
function parseCalendar(text) {
  const calendar = new ICAL.Component(ICAL.parse(text));
  const components = [...calendar.getAllSubcomponents('vevent'), ...calendar.getAllSubcomponents('vtodo')];
  return { calendar, components };
}

function calendarProblems(text) {
  let parsed;
  try {
    parsed = parseCalendar(text);
  } catch (e) {
    return [`the iCalendar does not parse: ${e.message}`];
  }
  const problems = [];
  if (parsed.calendar.name !== 'vcalendar') problems.push(`the calendar is a ${parsed.calendar.name}`);
  if (!parsed.calendar.getFirstPropertyValue('x-wr-calname')) problems.push('no X-WR-CALNAME');
  if (parsed.components.length === 0) problems.push('the VCALENDAR holds no component (RFC 5545 3.6)');
  for (const c of parsed.components) {
    for (const name of ['uid', 'dtstamp', 'sequence', 'last-modified', 'summary']) {
      if (c.getFirstPropertyValue(name) === null) problems.push(`a ${c.name} has no ${name.toUpperCase()}`);
    }
  }
  return problems;
}

// The OpenAPI document, queried by JSON pointer (arrays of tokens) so that schemas are compiled
// where they stand in it: their "#/components/schemas/X" refs then resolve against the document.
class Contract {
  constructor(doc) {
    this.doc = doc;
    this.ajv = new Ajv2020({ strict: false, allErrors: true });
    addFormats(this.ajv);
    // The document is not a schema itself: no meta-schema check, only a base for the refs.
    this.ajv.addSchema({ ...doc, $id: SPEC_ID }, undefined, undefined, false);
    this.validators = new Map();
    this.patterns = Object.keys(doc.paths ?? {}).map((pattern) => {
      const parts = pattern.split(/(\{[^}]+\})/).filter(Boolean);
      const isTemplate = (p) => p.startsWith('{');
      const regex = parts.map((p) => (isTemplate(p) ? '([^/]+)' : p.replace(/[.*+?^$()|[\]\\]/g, '\\$&')));
      // A literal path wins over a templated one (OpenAPI's rule); more literal text wins ties.
      const templated = parts.filter(isTemplate).length;
      const literal = parts.filter((p) => !isTemplate(p)).join('').length;
      return { pattern, regex: new RegExp(`^${regex.join('')}$`), templated, literal };
    }).sort((a, b) => a.templated - b.templated || b.literal - a.literal);
  }

  at(pointer) {
    return pointer.reduce((node, token) => (node == null ? undefined : node[token]), this.doc);
  }

  // Follows "$ref": "#/..." (e.g. to #/components/responses/Problem); returns the pointer too.
  follow(pointer) {
    for (let hops = 0; hops < 16; ++hops) {
      const node = this.at(pointer);
      const ref = node?.$ref;
      if (typeof ref !== 'string') return { node, pointer };
      pointer = refPointer(ref);
    }
    throw new Error(`$ref loop at ${showPointer(pointer)}`);
  }

  operations() {
    const methods = ['get', 'put', 'post', 'delete', 'options', 'head', 'patch', 'trace'];
    const list = [];
    for (const pattern of Object.keys(this.doc.paths ?? {})) {
      const item = this.follow(['paths', pattern]).node ?? {};
      for (const m of methods.filter((x) => item[x])) {
        list.push({ key: `${m.toUpperCase()} ${pattern}`, pointer: ['paths', pattern, m] });
      }
    }
    return list;
  }

  findOperation(method, path) {
    const match = this.patterns.find((p) => p.regex.test(path));
    if (!match) return { problem: `no path of the spec matches ${path}` };
    const item = this.follow(['paths', match.pattern]);
    const op = item.node?.[method.toLowerCase()];
    if (!op) return { problem: `the spec has no ${method} for ${match.pattern}` };
    return { key: `${method} ${match.pattern}`, pointer: [...item.pointer, method.toLowerCase()], op };
  }

  validate(pointer, value) {
    const ref = `${SPEC_ID}#/${pointer.map((t) => encodeURIComponent(escapePointer(t))).join('/')}`;
    if (!this.validators.has(ref)) {
      try {
        this.validators.set(ref, this.ajv.compile({ $ref: ref }));
      } catch (e) {
        this.validators.set(ref, { error: e.message });
      }
    }
    const validator = this.validators.get(ref);
    if (validator.error) return [`the schema at ${showPointer(pointer)} does not compile: ${validator.error}`];
    return validator(value) ? [] : describeErrors(validator.errors);
  }

  // What is wrong with this answer to `method path` by the spec; also the operation's key.
  check(method, path, answer) {
    const found = this.findOperation(method, path);
    if (found.problem) return { problems: [found.problem] };
    const responses = found.op.responses ?? {};
    const status = String(answer.status);
    const key = [status, `${status[0]}XX`, 'default'].find((k) => k in responses);
    if (!key) {
      const documented = Object.keys(responses).join(', ');
      return { key: found.key, problems: [`status ${status} is not documented (documented: ${documented})`] };
    }
    const response = this.follow([...found.pointer, 'responses', key]);
    const problems = this.checkHeaders(response.node, answer);
    problems.push(...this.checkBody(response, answer, `${found.key} ${key}`));
    return { key: found.key, problems };
  }

  checkHeaders(response, answer) {
    const problems = [];
    for (const [name, header] of Object.entries(response?.headers ?? {})) {
      const h = header?.$ref ? this.follow(refPointer(header.$ref)).node : header;
      if (h?.required && answer.headers[name.toLowerCase()] === undefined) {
        problems.push(`required header ${name} is missing`);
      }
    }
    return problems;
  }

  checkBody(response, answer, where) {
    const content = response.node?.content ?? {};
    const documented = Object.keys(content);
    const media = mediaTypeOf(answer.headers['content-type']);
    if (answer.body.length === 0) {
      const mayBeEmpty = [204, 304].includes(answer.status) || documented.length === 0;
      return mayBeEmpty ? [] : [`the body is empty; ${where} documents ${documented.join(', ')}`];
    }
    if (documented.length === 0) {
      return [`${where} documents no content, but the answer has a ${media || 'untyped'} body`];
    }
    const mediaKey = documented.find((k) => mediaMatches(k, media));
    if (!mediaKey) {
      const listed = documented.join(', ');
      return [`Content-Type ${media || '(none)'} is not documented for ${where} (documented: ${listed})`];
    }
    if (media === 'text/calendar') return calendarProblems(answer.body.toString('utf8'));
    if (!isJson(media)) return [];
    let value;
    try {
      value = JSON.parse(answer.body.toString('utf8'));
    } catch (e) {
      return [`the ${media} body is not JSON: ${e.message}`];
    }
    const problems = [];
    if (content[mediaKey]?.schema === undefined) {
      problems.push(`${where} ${mediaKey} has no schema to check the JSON body against`);
    } else {
      problems.push(...this.validate([...response.pointer, 'content', mediaKey, 'schema'], value));
    }
    if (media === 'application/problem+json') {
      const problem = ['components', 'schemas', 'Problem'];
      if (!this.at(problem)) {
        problems.push('the spec has no #/components/schemas/Problem');
      } else {
        // Said once when the documented schema is the Problem schema itself.
        const more = this.validate(problem, value).filter((p) => !problems.includes(p));
        problems.push(...more.map((p) => `Problem: ${p}`));
      }
    }
    return problems;
  }
}

// Validates the document against the OpenAPI schema of its version; the errors are failures,
// but the requests still run (as long as it parses) so that one run shows everything.
async function loadSpec(path) {
  const validator = new Validator();
  const result = await validator.validate(path);
  const doc = YAML.parse(readFileSync(path, 'utf8'));
  if (result.valid) {
    console.log(`spec ${path}: valid OpenAPI ${validator.version}`);
    return { doc, errors: [] };
  }
  const errors = describeErrors(result.errors);
  console.log(`FAIL spec ${path} is not a valid OpenAPI document:`);
  for (const e of errors) console.log(`       - ${e}`);
  return { doc, errors };
}

// ------------------------------------------------------------------------------- the runner

class Runner {
  constructor(config, contract) {
    this.config = config;
    this.contract = contract;
    this.requests = 0;
    this.failures = [];
    this.seen = new Map();  // operation key -> Set of statuses
    this.problemTypes = new Map();  // problem type -> Set of statuses it came with
  }

  // One request: `expect` is the status the server must give (what the case is about); the
  // answer is then checked against the spec whatever it was. `verify(answer)` may add problems:
  // what the document says in words.
  async check(c) {
    const { method = 'GET', path, role, json, headers, expect, declaredLength, verify } = c;
    let { body, type } = c;
    if (json !== undefined) {
      body = JSON.stringify(json);
      type ??= 'application/json';
    }
    const token = role ? this.config.tokens[role] : undefined;
    const line = `${method} ${path}${role ? ` (${role})` : ''}`;
    let answer;
    try {
      answer = await send(this.config.url, { method, path, token, body, type, headers, declaredLength });
    } catch (e) {
      return this.report(line, '---', [`no answer: ${e.message}`]);
    }
    const problems = [];
    if (answer.status !== expect) {
      const detail = answer.body.toString('utf8').slice(0, 300);
      problems.push(`expected status ${expect}, got ${answer.status}: ${detail}`);
    }
    const verdict = this.contract.check(method, path.split('?')[0], answer);
    if (verdict.key) {
      if (!this.seen.has(verdict.key)) this.seen.set(verdict.key, new Set());
      this.seen.get(verdict.key).add(String(answer.status));
    }
    problems.push(...verdict.problems, ...this.checkProblem(answer));
    if (verify) problems.push(...verify(answer));
    this.report(line, answer.status, problems);
    return answer;
  }

  // RFC 9457: a problem's status is the answer's; its type is remembered, to be looked up.
  checkProblem(answer) {
    if (mediaTypeOf(answer.headers['content-type']) !== 'application/problem+json') return [];
    let problem;
    try {
      problem = JSON.parse(answer.body.toString('utf8'));
    } catch {
      return [];  // said by the schema check
    }
    if (typeof problem?.type === 'string') {
      if (!this.problemTypes.has(problem.type)) this.problemTypes.set(problem.type, new Set());
      this.problemTypes.get(problem.type).add(answer.status);
    }
    if (problem?.status === answer.status) return [];
    return [`the problem's status ${problem?.status} is not the answer's ${answer.status}`];
  }

  report(line, status, problems) {
    ++this.requests;
    console.log(`${problems.length ? 'FAIL' : 'ok  '} ${line} -> ${status}`);
    for (const p of problems) console.log(`       - ${p}`);
    if (problems.length) this.failures.push({ line, status, problems });
  }

  // The case as `role`, after the same request with no token, a bogus one and every role not
  // in `allowed`: the auth errors every secured operation has.
  async guarded(c, allowed) {
    await this.check({ ...c, role: undefined, expect: 401 });
    await this.check({ ...c, role: 'bogus', expect: 401 });
    for (const role of ROLES.filter((r) => !allowed.includes(r))) {
      await this.check({ ...c, role, expect: 403 });
    }
    // Out of scope: the path names a site or mission of another site than the token's.
    if (this.config.tokens.scoped && /\/(sites|missions)\/[^/?]+/.test(c.path)) {
      await this.check({ ...c, role: 'scoped', expect: 403 });
    }
    return this.check(c);
  }

  // Over the body limit, declared in the head and never sent.
  oversize(method, path, role, type) {
    return this.check({ method, path, role, type, declaredLength: OVERSIZE_BYTES, expect: 413 });
  }

  // Every operation needs a 2xx; documented statuses no case produced are listed for information.
  coverage() {
    let covered = 0;
    const operations = this.contract.operations();
    for (const { key, pointer } of operations) {
      const seen = this.seen.get(key) ?? new Set();
      if ([...seen].some((s) => s.startsWith('2'))) {
        ++covered;
      } else {
        this.report(`coverage ${key}`, 'none', ['no request got a 2xx answer from this operation']);
      }
      const documented = Object.keys(this.contract.at([...pointer, 'responses']) ?? {});
      const exercised = (s) => [...seen].some((x) => x === s || `${x[0]}XX` === s);
      const missed = documented.filter((s) => s !== 'default' && !exercised(s));
      if (missed.length) console.log(`info ${key}: documented but not exercised: ${missed.join(', ')}`);
    }
    return { covered, total: operations.length };
  }
}

// ------------------------------------------------------------------------------- the cases

const T0 = Date.parse('2026-12-07T09:00:00Z') / 1000;  // Monday 10:00 in Rome
const rfc3339 = (t) => new Date(t * 1000).toISOString().replace(/\.000Z$/, 'Z');

async function serviceCases(run) {
  await run.check({ path: '/healthz', expect: 200 });
  await run.check({ path: '/readyz', expect: 200 });
  const served = await run.check({ path: '/api/v1/openapi.yaml', expect: 200 });
  if (served && served.body.toString('utf8') !== readFileSync(run.config.spec, 'utf8')) {
    console.log('info the server serves another openapi.yaml than the one checked here (rebuild it)');
  }
  await run.guarded({ path: '/metrics', role: 'viewer', expect: 200 }, READERS);
  const retention = (answer) => {
    if (answer.status !== 200) return [];
    const days = JSON.parse(answer.body.toString('utf8')).detections_and_trajectories?.kept_days_after_mission_end;
    return days === 30 ? [] : [`the default retention is 30 days, it says ${days}`];
  };
  const privacy = { path: '/api/v1/privacy', role: 'operator', expect: 200, verify: retention };
  await run.guarded(privacy, ['operator']);
}

async function siteCases(run, ids) {
  const create = { method: 'POST', path: '/api/v1/sites', role: 'operator' };
  const site = { id: ids.site, name: 'Contract shop', timezone: 'Europe/Rome' };
  await run.guarded({ ...create, json: site, expect: 201 }, ['operator']);
  const other = { id: ids.other, timezone: 'UTC', cell_size: 0.25, slot_minutes: 30 };
  await run.check({ ...create, json: other, expect: 201 });
  await run.check({ ...create, json: { id: ids.site, timezone: 'UTC' }, expect: 409 });
  await run.check({ ...create, body: '{not json', type: 'application/json', expect: 400 });
  await run.check({ ...create, json: { id: `${ids.site}-x` }, expect: 400 });
  await run.check({ ...create, json: { id: `${ids.site}-x`, timezone: 'Mars/Base' }, expect: 400 });
  const plain = JSON.stringify({ id: `${ids.site}-x`, timezone: 'UTC' });
  await run.check({ ...create, body: plain, type: 'text/plain', expect: 415 });
  if (run.config.tokens.scoped) {  // a site outside the token's scope
    await run.check({ ...create, role: 'scoped', json: { id: `${ids.site}-x`, timezone: 'UTC' }, expect: 403 });
  }
  await run.oversize('POST', '/api/v1/sites', 'operator', 'application/json');
  await run.guarded({ path: '/api/v1/sites', role: 'viewer', expect: 200 }, EVERYONE);
  await run.check({ path: '/api/v1/sites', role: 'robot', expect: 200 });
  await run.guarded({ path: `/api/v1/sites/${ids.site}`, role: 'viewer', expect: 200 }, EVERYONE);
  await run.check({ path: `/api/v1/sites/${ids.nowhere}`, role: 'viewer', expect: 404 });
  const patch = { method: 'PATCH', path: `/api/v1/sites/${ids.other}`, role: 'operator' };
  const hours = ['mon-sat 08:00-21:00', 'sun 09:00-13:00'];
  const stored = (answer) => {
    const got = JSON.stringify(JSON.parse(answer.body.toString('utf8')).opening_hours);
    return got === JSON.stringify(hours) ? [] : [`opening hours stored as ${got}`];
  };
  await run.guarded({ ...patch, json: { opening_hours: hours }, expect: 200 }, ['operator']);
  await run.check({ path: patch.path, role: 'viewer', expect: 200, verify: stored });
  await run.check({ ...patch, json: { timezone: 'UTC', name: 'Depot' }, expect: 200 });  // unchanged
  await run.check({ ...patch, json: { opening_hours: null }, expect: 200 });
  await run.check({ ...patch, json: { opening_hours: ['sun 13:00-09:00'] }, expect: 400 });
  await run.check({ ...patch, json: { opening_hours: [] }, expect: 400 });
  await run.check({ ...patch, json: { colour: 'red' }, expect: 400 });
  await run.check({ ...patch, json: { cell_size: 0.5 }, expect: 409 });
  await run.check({ ...patch, path: `/api/v1/sites/${ids.nowhere}`, json: { name: 'x' }, expect: 404 });
  await run.check({ ...patch, body: '{"name": "x"}', type: 'text/plain', expect: 415 });
  await run.oversize('PATCH', `/api/v1/sites/${ids.other}`, 'operator', 'application/json');
}

async function zoneCases(run, ids) {
  const zones = `/api/v1/sites/${ids.site}/zones`;
  const aisle = { name: 'aisle', polygon: [[0, 0], [4, 0], [4, 2], [0, 2]] };
  const post = { method: 'POST', path: zones, role: 'operator' };
  await run.guarded({ ...post, json: aisle, expect: 201 }, ['operator']);
  await run.check({ ...post, json: aisle, expect: 200 });  // replaced
  const hall = { name: 'hall', polygon: [[5, 0], [9, 0], [9, 3], [5, 3]] };
  await run.check({ ...post, json: hall, expect: 201 });
  await run.check({ ...post, json: { name: 'temp', polygon: [[0, 0], [1, 0], [0, 1]] }, expect: 201 });
  await run.check({ ...post, json: { name: 'z', polygon: [[0, 0], [1, 1]] }, expect: 400 });
  // ?zones= lists names with commas, so a name cannot hold one.
  await run.check({ ...post, json: { name: 'a,b', polygon: [[0, 0], [1, 0], [0, 1]] }, expect: 400 });
  await run.check({ ...post, json: { name: 'z', polygon: [[0, 0], [1, 'a'], [2, 0]] }, expect: 400 });
  await run.check({ ...post, body: JSON.stringify(aisle), type: 'text/plain', expect: 415 });
  await run.check({ ...post, path: `/api/v1/sites/${ids.nowhere}/zones`, json: aisle, expect: 404 });
  await run.oversize('POST', zones, 'operator', 'application/json');
  await run.guarded({ path: zones, role: 'viewer', expect: 200 }, READERS);
  await run.check({ path: `/api/v1/sites/${ids.nowhere}/zones`, role: 'viewer', expect: 404 });
  const remove = { method: 'DELETE', path: `${zones}/temp`, role: 'operator' };
  await run.guarded({ ...remove, expect: 204 }, ['operator']);
  await run.check({ ...remove, expect: 404 });  // gone
  await run.check({ ...remove, path: `/api/v1/sites/${ids.nowhere}/zones/temp`, expect: 404 });
}

async function missionCases(run, ids) {
  const start = { method: 'POST', path: `/api/v1/sites/${ids.site}/missions`, role: 'robot' };
  const mission = { id: ids.mission, robot: 'r1', start: rfc3339(T0) };
  await run.guarded({ ...start, json: mission, expect: 201 }, ['robot']);
  await run.check({ ...start, json: mission, expect: 200 });  // idempotent
  await run.check({ ...start, expect: 201 });  // no body: a generated id
  const elsewhere = `/api/v1/sites/${ids.other}/missions`;
  await run.check({ ...start, path: elsewhere, json: { id: ids.mission }, expect: 409 });
  await run.check({ ...start, json: { id: 5 }, expect: 400 });
  await run.check({ ...start, body: '[1,', type: 'application/json', expect: 400 });
  await run.check({ ...start, body: JSON.stringify(mission), type: 'text/plain', expect: 415 });
  const nowhere = `/api/v1/sites/${ids.nowhere}/missions`;
  await run.check({ ...start, path: nowhere, json: { id: `${ids.mission}-x` }, expect: 404 });
  await run.oversize('POST', start.path, 'robot', 'application/json');
  await run.guarded({ path: start.path, role: 'viewer', expect: 200 }, EVERYONE);
  await run.check({ path: nowhere, role: 'viewer', expect: 404 });
}

function ingestBodies() {
  const poses = [], points = [];
  for (let k = 0; k <= 600; k += 2) {
    poses.push({ t: T0 + k, x: 2, y: 1, yaw: 0 });
    points.push({ t: rfc3339(T0 + k), x: 1, y: 1 });
  }
  const walker = points.slice(0, 10).map((p) => ({ ...p, x: 3 }));
  const seen = [0, 1, 2, 3, 4].map((k) => ({ t: T0 + 100 + 0.1 * k, x: 3 + 0.05 * k, y: 1, z: 0.9,
    probability: 0.9 }));
  return {
    poses,
    tracks: [{ track_id: 7, points }, { track_id: 'walker', points: walker }],
    dirt: [
      { t: T0 + 5, x: 3.1, y: 1.1, score: 9.5, dirty: true, samples: 40 },
      { t: T0 + 6, x: 2.1, y: 1.1, score: 1, dirty: false },
    ],
    detections: { detector: 'lidar', detections: seen },
  };
}

// The JSON ingest routes of a mission: success, bad bodies, wrong type, unknown mission, oversize.
async function ingestCases(run, ids) {
  const bodies = ingestBodies();
  const bad = {
    poses: [{ t: 1, x: 'NaN', y: 0, yaw: 0 }],
    tracks: [{ track_id: 1, points: [{ t: 'yesterday', x: 0, y: 0 }] }],
    dirt: [{ t: 1, x: 0, y: 0, score: 1, dirty: 'yes' }],
    detections: { detector: 'sonar', detections: [{ t: T0, x: 0, y: 0 }] },
  };
  for (const kind of ['poses', 'tracks', 'dirt', 'detections']) {
    const c = { method: 'POST', path: `/api/v1/missions/${ids.mission}/${kind}`, role: 'robot' };
    await run.guarded({ ...c, json: bodies[kind], expect: 200 }, ['robot']);
    await run.check({ ...c, json: bad[kind], expect: 400 });
    await run.check({ ...c, body: JSON.stringify(bodies[kind]), type: 'text/plain', expect: 415 });
    const nowhere = `/api/v1/missions/${ids.nowhere}/${kind}`;
    await run.check({ ...c, path: nowhere, json: bodies[kind], expect: 404 });
    await run.oversize('POST', c.path, 'robot', 'application/json');
  }
}

const PCD = 'pointclouds/fast_gicp/251370668.pcd';  // a real 69k-point scan with people in it
const BIN = 'pointclouds/kitti/000000_Pedestrian_0.bin';  // 377 float32 x, y, z, i records

async function lidarCases(run, ids) {
  const pcd = readFileSync(`${run.config.data}/${PCD}`);
  const bin = readFileSync(`${run.config.data}/${BIN}`);
  const cloud = { body: pcd, type: 'application/x-pcd' };
  const stateless = { method: 'POST', path: '/api/v1/perception/lidar', role: 'robot' };
  await run.guarded({ ...stateless, ...cloud, expect: 200 }, ['robot']);
  await run.check({ ...stateless, path: `${stateless.path}?candidates=true`, ...cloud, expect: 200 });
  await run.check({ ...stateless, body: bin, type: 'application/octet-stream', expect: 200 });
  const cut = bin.subarray(0, 10);
  await run.check({ ...stateless, body: cut, type: 'application/octet-stream', expect: 400 });
  await run.check({ ...stateless, body: 'not a cloud', type: 'application/x-pcd', expect: 400 });
  await run.check({ ...stateless, body: bin, type: 'application/json', expect: 415 });
  await run.oversize('POST', stateless.path, 'robot', 'application/octet-stream');
  const query = `t=${rfc3339(T0 + 200)}&x=5&y=5&yaw=0`;
  const path = `/api/v1/missions/${ids.mission}/frames/lidar`;
  const frame = { method: 'POST', path: `${path}?${query}`, role: 'robot' };
  await run.guarded({ ...frame, ...cloud, expect: 200 }, ['robot']);
  await run.check({ ...frame, path: `${path}?x=5&y=5&yaw=0`, ...cloud, expect: 400 });  // no t
  await run.check({ ...frame, body: bin, type: 'application/json', expect: 415 });
  const nowhere = `/api/v1/missions/${ids.nowhere}/frames/lidar?${query}`;
  await run.check({ ...frame, path: nowhere, ...cloud, expect: 404 });
  await run.oversize('POST', frame.path, 'robot', 'application/x-pcd');
}

const png = (name, data) => ({ name, filename: `${name}.png`, type: 'image/png', data });
const metadata = (m) => ({ name: 'metadata', type: 'application/json', data: JSON.stringify(m) });

async function floorCases(run, ids, images) {
  const frame = [png('color', images.color), png('depth', images.depth)];
  const stateless = { method: 'POST', path: '/api/v1/perception/floor', role: 'robot' };
  await run.guarded({ ...stateless, ...multipart(frame), expect: 200 }, ['robot']);
  await run.check({ ...stateless, ...multipart([png('color', images.color)]), expect: 400 });
  const eightBitDepth = [png('color', images.color), png('depth', images.color)];
  await run.check({ ...stateless, ...multipart(eightBitDepth), expect: 400 });
  await run.check({ ...stateless, json: {}, expect: 415 });
  await run.oversize('POST', stateless.path, 'robot', 'multipart/form-data; boundary=x');
  const path = `/api/v1/missions/${ids.mission}/frames/floor`;
  const mission = { method: 'POST', path, role: 'robot' };
  const at = (t, x) => metadata({ t: rfc3339(t), pose: { x, y: 0, yaw: 0 } });
  await run.guarded({ ...mission, ...multipart([...frame, at(T0 + 300, 0)]), expect: 200 }, ['robot']);
  await run.check({ ...mission, ...multipart([...frame, at(T0 + 301, 0.05)]), expect: 200 });
  const noPose = metadata({ t: rfc3339(T0 + 302) });
  await run.check({ ...mission, ...multipart([...frame, noPose]), expect: 400 });
  await run.check({ ...mission, json: {}, expect: 415 });
  const nowhere = `/api/v1/missions/${ids.nowhere}/frames/floor`;
  await run.check({ ...mission, path: nowhere, ...multipart([...frame, at(T0 + 303, 0)]), expect: 404 });
  await run.oversize('POST', path, 'robot', 'multipart/form-data; boundary=x');
}

// The floor images a site keeps once it opts in: listed, fetched and deleted by operators only.
async function floorImageCases(run, ids, images) {
  const site = `/api/v1/sites/${ids.site}`;
  const optIn = { method: 'PATCH', path: site, role: 'operator', json: { floor_image_days: 3650 } };
  await run.check({ ...optIn, expect: 200 });
  await run.check({ ...optIn, json: { floor_image_days: -1 }, expect: 400 });
  const frame = [png('color', images.color), png('depth', images.depth),
    metadata({ t: rfc3339(T0 + 310), pose: { x: 0.1, y: 0, yaw: 0 } })];
  await run.check({ method: 'POST', path: `/api/v1/missions/${ids.mission}/frames/floor`,
    role: 'robot', ...multipart(frame), expect: 200 });
  const list = { path: `${site}/floor-images?mission=${ids.mission}`, role: 'operator' };
  const listed = await run.guarded({ ...list, expect: 200 }, ['operator']);
  const kept = listed?.status === 200 ? JSON.parse(listed.body.toString('utf8')).images : [];
  if (kept.length !== 1) run.report('floor images kept', 'list', [`${kept.length} images, not 1`]);
  await run.check({ ...list, path: `${site}/floor-images?limit=0`, expect: 400 });
  await run.check({ ...list, path: `/api/v1/sites/${ids.nowhere}/floor-images`, expect: 404 });
  if (!kept.length) return;
  for (const part of ['color', 'depth']) {
    const same = (answer) => {
      const sent = images[part];
      return answer.status !== 200 || Buffer.compare(answer.body, sent) === 0 ? [] : [`${part} differs from what was sent`];
    };
    await run.guarded({ path: kept[0][part], role: 'operator', expect: 200, verify: same }, ['operator']);
  }
  const remove = { method: 'DELETE', path: `${site}/floor-images/${kept[0].id}`, role: 'operator' };
  await run.guarded({ ...remove, expect: 204 }, ['operator']);
  await run.check({ ...remove, expect: 404 });
  await run.check({ path: kept[0].color, role: 'operator', expect: 404 });
  await run.check({ ...optIn, json: { floor_image_days: 0 }, expect: 200 });
}

// Forward-camera frames: the floor frame's depth stands in (seen through the forward camera's
// model, its floor is too steep to be one: no floor, no people), with and without colour.
async function rgbdCases(run, ids, images) {
  const depth = png('depth', images.depth), color = png('color', images.color);
  const stateless = { method: 'POST', path: '/api/v1/perception/rgbd', role: 'robot' };
  await run.guarded({ ...stateless, ...multipart([depth, color]), expect: 200 }, ['robot']);
  await run.check({ ...stateless, ...multipart([depth]), expect: 200 });
  await run.check({ ...stateless, ...multipart([color]), expect: 400 });  // no depth
  await run.check({ ...stateless, ...multipart([png('depth', images.color)]), expect: 400 });
  const badIntrinsics = metadata({ intrinsics: { fx: 0, fy: 525, cx: 319.5, cy: 239.5 } });
  await run.check({ ...stateless, ...multipart([depth, badIntrinsics]), expect: 400 });
  await run.check({ ...stateless, json: {}, expect: 415 });
  await run.oversize('POST', stateless.path, 'robot', 'multipart/form-data; boundary=x');
  const path = `/api/v1/missions/${ids.mission}/frames/rgbd`;
  const mission = { method: 'POST', path, role: 'robot' };
  const at = (t) => metadata({ t: rfc3339(t), pose: { x: 0, y: 0, yaw: 0 } });
  await run.guarded({ ...mission, ...multipart([depth, color, at(T0 + 400)]), expect: 200 }, ['robot']);
  await run.check({ ...mission, ...multipart([depth, metadata({ t: rfc3339(T0 + 401) })]), expect: 400 });
  await run.check({ ...mission, json: {}, expect: 415 });
  const nowhere = `/api/v1/missions/${ids.nowhere}/frames/rgbd`;
  await run.check({ ...mission, path: nowhere, ...multipart([depth, at(T0 + 402)]), expect: 404 });
  await run.oversize('POST', path, 'robot', 'multipart/form-data; boundary=x');
}

// Scans last among the tracker's inputs: the person they follow is still a live track after.
async function scanCases(run, ids) {
  const scan = walkingScan(0, T0 + 700);
  const { t, pose, ...laser } = scan;
  const stateless = { method: 'POST', path: '/api/v1/perception/scan2d', role: 'robot' };
  await run.guarded({ ...stateless, json: laser, expect: 200 }, ['robot']);
  await run.check({ ...stateless, json: { ...laser, angle_increment: 0 }, expect: 400 });
  await run.check({ ...stateless, body: JSON.stringify(laser), type: 'text/plain', expect: 415 });
  await run.oversize('POST', stateless.path, 'robot', 'application/json');
  const path = `/api/v1/missions/${ids.mission}/frames/scan2d`;
  const mission = { method: 'POST', path, role: 'robot' };
  await run.guarded({ ...mission, json: scan, expect: 200 }, ['robot']);
  for (let k = 1; k < 10; ++k) {
    await run.check({ ...mission, json: walkingScan(k, T0 + 700), expect: 200 });
  }
  await run.check({ ...mission, json: { ...laser, t }, expect: 400 });  // no pose
  await run.check({ ...mission, body: JSON.stringify(scan), type: 'text/plain', expect: 415 });
  const nowhere = `/api/v1/missions/${ids.nowhere}/frames/scan2d`;
  await run.check({ ...mission, path: nowhere, json: scan, expect: 404 });
  await run.oversize('POST', path, 'robot', 'application/json');
  const live = `/api/v1/missions/${ids.mission}/tracks/live`;
  await run.guarded({ path: live, role: 'viewer', expect: 200 }, EVERYONE);
  const unknown = `/api/v1/missions/${ids.nowhere}/tracks/live`;
  await run.check({ path: unknown, role: 'viewer', expect: 404 });
}

// Ends the mission; after that every write to it is a conflict.
async function endCases(run, ids, images) {
  const mission = `/api/v1/missions/${ids.mission}`;
  await run.guarded({ path: mission, role: 'viewer', expect: 200 }, EVERYONE);
  await run.check({ path: `/api/v1/missions/${ids.nowhere}`, role: 'viewer', expect: 404 });
  const end = { method: 'POST', path: `${mission}/end`, role: 'robot' };
  await run.check({ ...end, json: { end: 'soon' }, expect: 400 });
  await run.check({ ...end, body: '{}', type: 'text/plain', expect: 415 });
  await run.check({ ...end, path: `/api/v1/missions/${ids.nowhere}/end`, expect: 404 });
  await run.oversize('POST', end.path, 'robot', 'application/json');
  const ended = await run.guarded({ ...end, json: { end: rfc3339(T0 + 1500) }, expect: 200 }, ['robot']);
  // "Ending an ended mission again answers the same mission": the end time stays as it was.
  const same = (again) => {
    const [first, second] = [ended, again].map((a) => a?.body.toString('utf8'));
    return first === second ? [] : [`ending it again changed the mission: ${first} -> ${second}`];
  };
  await run.check({ ...end, expect: 200, verify: same });
  const bodies = ingestBodies();
  for (const kind of ['poses', 'tracks', 'dirt', 'detections']) {
    await run.check({ method: 'POST', path: `${mission}/${kind}`, role: 'robot', json: bodies[kind], expect: 409 });
  }
  const write = { method: 'POST', role: 'robot', expect: 409 };
  const pcd = readFileSync(`${run.config.data}/${PCD}`);
  const query = `t=${rfc3339(T0 + 1600)}&x=5&y=5&yaw=0`;
  await run.check({ ...write, path: `${mission}/frames/lidar?${query}`, body: pcd, type: 'application/x-pcd' });
  const late = metadata({ t: T0 + 1600, pose: { x: 0, y: 0, yaw: 0 } });
  const floor = [png('color', images.color), png('depth', images.depth), late];
  await run.check({ ...write, path: `${mission}/frames/floor`, ...multipart(floor) });
  await run.check({ ...write, path: `${mission}/frames/rgbd`, ...multipart([png('depth', images.depth), late]) });
  await run.check({ ...write, path: `${mission}/frames/scan2d`, json: walkingScan(0, T0 + 1600) });
  await run.check({ path: `${mission}/tracks/live`, role: 'viewer', expect: 200 });  // none live
}

async function layerCases(run, ids) {
  const layers = `/api/v1/sites/${ids.site}/layers`;
  const get = (path, expect, role = 'viewer') => run.check({ path, role, expect });
  await run.guarded({ path: `${layers}/presence?slot=mon-10`, role: 'viewer', expect: 200 }, READERS);
  await get(`${layers}/person_seconds?mission=${ids.mission}`, 200, 'operator');
  await get(`${layers}/dirt?mission=${ids.mission}`, 200);
  await get(`${layers}/presence?at=${rfc3339(T0 + 86400)}&model=fremen&bbox=0,0,4,2`, 200);
  await get(`${layers}/presence`, 400);
  await get(`${layers}/presence?slot=noon`, 400);
  await get(`${layers}/presence?slot=mon-10&bbox=-1e5,-1e5,1e5,1e5`, 422);
  await get(`${layers}/smell?slot=mon-10`, 404);
  await get(`/api/v1/sites/${ids.nowhere}/layers/presence?slot=mon-10`, 404);
  const heatmaps = `/api/v1/sites/${ids.site}/heatmaps`;
  const heatmap = `${heatmaps}/presence.png?slot=mon-10&scale=2`;
  const image = await run.guarded({ path: heatmap, role: 'viewer', expect: 200 }, READERS);
  const etag = { 'If-None-Match': image?.headers.etag ?? '"none"' };
  await run.check({ path: heatmap, role: 'viewer', headers: etag, expect: 304 });
  await get(`${heatmaps}/presence.png?slot=mon-10&scale=99`, 400);
  await get(`/api/v1/sites/${ids.nowhere}/heatmaps/presence.png?slot=mon-10`, 404);
  await run.guarded({ path: `${heatmaps}/dirt.json?mission=${ids.mission}`, role: 'viewer', expect: 200 }, READERS);
  await get(`${heatmaps}/presence.json`, 400);
  await get(`/api/v1/sites/${ids.nowhere}/heatmaps/presence.json?slot=mon-10`, 404);
  // The mission's lidar frame went into the site's static map when the mission ended.
  for (const name of ['static-map.png', 'static-map.json']) {
    await run.guarded({ path: `/api/v1/sites/${ids.site}/${name}`, role: 'viewer', expect: 200 }, READERS);
    await get(`/api/v1/sites/${ids.other}/${name}`, 404);  // no lidar frame there yet
    await get(`/api/v1/sites/${ids.nowhere}/${name}`, 404);
  }
}

async function planningCases(run, ids) {
  const site = `/api/v1/sites/${ids.site}`;
  const nowhere = `/api/v1/sites/${ids.nowhere}`;
  const get = (path, expect, extra = {}) => run.check({ path, role: 'viewer', expect, ...extra });
  const window = `from=${rfc3339(T0 - 3600)}&to=${rfc3339(T0 + 3 * 3600)}`;
  const when = `${site}/when-to-clean?zone=aisle&duration=PT30M&${window}`;
  await run.guarded({ path: when, role: 'viewer', expect: 200 }, READERS);
  await get(`${site}/when-to-clean`, 400);
  await get(`${site}/when-to-clean?zone=aisle&duration=45min`, 400);
  await get(`${site}/when-to-clean?zone=roof`, 404);
  await get(`${nowhere}/when-to-clean?zone=aisle`, 404);
  const where = `${site}/where-to-clean?at=${rfc3339(T0 + 600)}&duration=PT20M`;
  await run.guarded({ path: where, role: 'viewer', expect: 200 }, READERS);
  await get(`${site}/where-to-clean?at=tomorrow`, 400);
  await get(`${nowhere}/where-to-clean`, 404);
  const schedule = `${site}/schedule?date=2026-12-07&duration=PT1H`;
  await run.guarded({ path: schedule, role: 'viewer', expect: 200 }, READERS);
  await get(`${schedule}&format=ics`, 200, { role: 'operator' });
  await get(`${site}/schedule?date=2026-12-07`, 200, { headers: { Accept: 'text/calendar' } });
  await get(`${site}/schedule`, 400);
  await get(`${site}/schedule?date=2026-12-07&format=pdf`, 400);
  await get(`${site}/schedule?date=2026-12-07&zones=nope`, 404);
  await get(`${nowhere}/schedule?date=2026-12-07`, 404);
}

// Calendar feeds: made and revoked by operators, subscribed to by URL with no header.
async function feedCases(run, ids) {
  const feeds = `/api/v1/sites/${ids.site}/calendar-feeds`;
  const post = { method: 'POST', path: feeds, role: 'operator' };
  const made = await run.guarded({ ...post, json: { name: `${ids.site}-wall` }, expect: 201 }, ['operator']);
  await run.check({ ...post, json: { name: `${ids.site}-wall` }, expect: 409 });
  await run.check({ ...post, json: { title: 'no name' }, expect: 400 });
  await run.check({ ...post, body: '{"name":"x"}', type: 'text/plain', expect: 415 });
  await run.check({ ...post, path: `/api/v1/sites/${ids.nowhere}/calendar-feeds`, json: { name: 'x' }, expect: 404 });
  await run.oversize('POST', feeds, 'operator', 'application/json');
  const listed = (answer) => (answer.status !== 200 ||
    JSON.parse(answer.body).feeds.some((f) => f.name === `${ids.site}-wall`) ? [] : ['the new feed is not listed']);
  await run.guarded({ path: feeds, role: 'operator', expect: 200, verify: listed }, ['operator']);
  await run.check({ path: `/api/v1/sites/${ids.nowhere}/calendar-feeds`, role: 'operator', expect: 404 });
  const url = made ? JSON.parse(made.body).url : '/api/v1/calendar-feeds/none/schedule.ics';
  // Every day of the feed, planned by the same rules as the day schedule; stable UIDs.
  const sevenDays = (answer) => {
    const { components } = parseCalendar(answer.body.toString('utf8'));
    const days = new Set(components.map((c) => c.getFirstPropertyValue('uid').split('-').at(-2)));
    return components.length >= 7 ? [] : [`${components.length} components over 7 days (${[...days]})`];
  };
  const first = await run.check({ path: url, expect: 200, verify: sevenDays });
  const again = await run.check({ path: url, expect: 200 });
  if (first && again) {
    const uids = (a) => parseCalendar(a.body.toString('utf8')).components.map((c) => c.getFirstPropertyValue('uid'));
    if (JSON.stringify(uids(first)) !== JSON.stringify(uids(again))) run.report(`GET ${url}`, 200, ['UIDs changed']);
  }
  await run.check({ path: `${url}?days=1&zones=aisle`, expect: 200 });
  await run.check({ path: `${url}?days=40`, expect: 400 });
  // The feed's secret is no bearer token anywhere else.
  run.config.tokens.feed = url.split('/')[4];
  await run.check({ path: `/api/v1/sites/${ids.site}`, role: 'feed', expect: 403 });
  await run.check({ path: '/api/v1/calendar-feeds/cm_nothing/schedule.ics', expect: 404 });
  const revoke = { method: 'DELETE', path: `${feeds}/${ids.site}-wall`, role: 'operator' };
  await run.guarded({ ...revoke, expect: 204 }, ['operator']);
  await run.check({ ...revoke, expect: 404 });
  await run.check({ path: url, expect: 404 });
  // A site without zones still gets a calendar: one to-do saying so, no event.
  const noZones = (answer) => {
    const { components } = parseCalendar(answer.body.toString('utf8'));
    return components.length === 1 && components[0].name === 'vtodo' ? [] : ['not one VTODO'];
  };
  await run.check({ path: `/api/v1/sites/${ids.other}/schedule?date=2026-12-07&format=ics`, role: 'viewer', expect: 200, verify: noZones });
}

async function reportAndModelCases(run, ids) {
  for (const name of ['report.json', 'report.html']) {
    await run.guarded({ path: `/api/v1/missions/${ids.mission}/${name}`, role: 'viewer', expect: 200 }, READERS);
    await run.check({ path: `/api/v1/missions/${ids.nowhere}/${name}`, role: 'viewer', expect: 404 });
  }
  await run.guarded({ path: '/api/v1/models/lidar', role: 'viewer', expect: 200 }, EVERYONE);
  const activate = { method: 'POST', path: '/api/v1/models/lidar/active', role: 'operator' };
  await run.guarded({ ...activate, json: { version: 0 }, expect: 200 }, ['operator']);
  await run.check({ ...activate, json: { version: 99 }, expect: 404 });
  await run.check({ ...activate, json: { version: 'new' }, expect: 400 });
  await run.check({ ...activate, body: '{"version":0}', type: 'text/plain', expect: 415 });
  await run.oversize('POST', activate.path, 'operator', 'application/json');
}

// When the document has a route for problem types: every type it lists, and every one an answer
// carried, is served by the API with the status the answers came with; an unknown one is a 404.
async function problemTypeCases(run) {
  const route = run.contract.patterns.find((p) => /\/problems\/\{[^}]+\}$/.test(p.pattern));
  if (!route) return;
  const documented = run.contract.at(['components', 'schemas', 'Problem', 'properties', 'type', 'enum']) ?? [];
  const isUri = (t) => /^(\/|https?:)/.test(t);
  const types = new Set([...documented, ...run.problemTypes.keys()].filter(isUri));
  for (const type of types) {
    const statuses = [...(run.problemTypes.get(type) ?? [])];
    const sameStatus = (answer) => {
      let status;
      try {
        status = JSON.parse(answer.body.toString('utf8')).status;
      } catch {
        return [];  // said by the schema check
      }
      const other = statuses.filter((s) => s !== status);
      return other.length ? [`answers had this type with status ${other.join(', ')}; it says ${status}`] : [];
    };
    await run.check({ path: new URL(type, run.config.url).pathname, expect: 200, verify: sameStatus });
  }
  await run.check({ path: route.pattern.replace(/\{[^}]+\}$/, 'no-such-problem'), expect: 404 });
  const other = [...run.problemTypes.keys()].filter((t) => !isUri(t));
  if (other.length) console.log(`info problem types that are not URIs, not looked up: ${other.join(', ')}`);
}

async function main() {
  const config = parseArguments(process.argv.slice(2));
  const spec = await loadSpec(config.spec);
  const run = new Runner(config, new Contract(spec.doc));
  const tag = `c${Date.now().toString(36)}`;
  const ids = { site: tag, other: `${tag}-b`, nowhere: `${tag}-nowhere`, mission: `${tag}-m1` };
  const images = renderFloorFrame();
  await serviceCases(run);
  await siteCases(run, ids);
  await zoneCases(run, ids);
  await missionCases(run, ids);
  await ingestCases(run, ids);
  await lidarCases(run, ids);
  await floorCases(run, ids, images);
  await floorImageCases(run, ids, images);
  await rgbdCases(run, ids, images);
  await scanCases(run, ids);
  await endCases(run, ids, images);
  await layerCases(run, ids);
  await planningCases(run, ids);
  await feedCases(run, ids);
  await reportAndModelCases(run, ids);
  await problemTypeCases(run);
  const { covered, total } = run.coverage();
  const failed = run.failures.length + (spec.errors.length ? 1 : 0);
  console.log(`\n${run.requests} requests, ${run.failures.length} failed; ` +
    `${covered} of ${total} operations answered a 2xx; spec ${spec.errors.length ? 'INVALID' : 'valid'}`);
  console.log(failed ? 'contract: FAILED' : 'contract: all checks passed');
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error(`contract: ${e.stack ?? e}`);
  process.exit(2);
});
