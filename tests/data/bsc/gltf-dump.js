#!/usr/bin/env node
// Prints what a test needs to know about a .glb written by bsc-export, read
// with nothing but the glTF 2.0 specification's byte layout (independent of
// lipkit's own reader):
//   node gltf-dump.js <file.glb> summary          structure, one fact a line
//   node gltf-dump.js <file.glb> weights n1,n2,.. "time,n1,n2,..." lines, one
//                                                 per animation key
'use strict';
const fs = require('fs');
const [file, what, names] = process.argv.slice(2);
const b = fs.readFileSync(file);
const fail = (m) => { console.error('gltf-dump.js: ' + file + ': ' + m); process.exit(1); };
if (b.readUInt32LE(0) !== 0x46546c67 || b.readUInt32LE(4) !== 2) fail('not a GLB 2 file');
if (b.readUInt32LE(8) !== b.length) fail('length in the header differs from the file size');
const jsonLen = b.readUInt32LE(12);
if (b.readUInt32LE(16) !== 0x4e4f534a) fail('first chunk is not JSON');
const gltf = JSON.parse(b.subarray(20, 20 + jsonLen).toString('utf8'));
const binAt = 20 + jsonLen;
const binLen = b.readUInt32LE(binAt);
if (b.readUInt32LE(binAt + 4) !== 0x004e4942) fail('second chunk is not BIN');
const bin = b.subarray(binAt + 8, binAt + 8 + binLen);

function read(index) {
  const acc = gltf.accessors[index];
  const view = gltf.bufferViews[acc.bufferView];
  const comps = { SCALAR: 1, VEC3: 3 }[acc.type];
  const size = { 5126: 4, 5125: 4, 5123: 2 }[acc.componentType];
  const at = (view.byteOffset || 0) + (acc.byteOffset || 0);
  const out = [];
  for (let i = 0; i < acc.count * comps; ++i) {
    const p = at + i * size;
    out.push(acc.componentType === 5126 ? bin.readFloatLE(p)
             : acc.componentType === 5125 ? bin.readUInt32LE(p) : bin.readUInt16LE(p));
  }
  return out;
}

const mesh = gltf.meshes[0];
const prim = mesh.primitives[0];
const anim = gltf.animations[0];
const sampler = anim.samplers[anim.channels[0].sampler];
const times = read(sampler.input);
const weights = read(sampler.output);
const targetNames = mesh.extras.targetNames;
const n = prim.targets.length;
if (what === 'summary') {
  const pos = gltf.accessors[prim.attributes.POSITION];
  console.log('asset ' + gltf.asset.version + ' ' + gltf.asset.generator);
  console.log('bin bytes ' + binLen + ', buffer byteLength ' + gltf.buffers[0].byteLength);
  console.log('attributes ' + Object.keys(prim.attributes).join(' '));
  console.log('vertices ' + pos.count + ', triangles ' + gltf.accessors[prim.indices].count / 3);
  console.log('position bounds (m) ' + pos.min.map((v) => v.toFixed(4)).join(' ') + ' / ' +
              pos.max.map((v) => v.toFixed(4)).join(' '));
  console.log('targets ' + n + ', target attributes ' + Object.keys(prim.targets[0]).join(' '));
  const kinds = { dense: 0, sparse: 0, zero: 0 };
  for (const t of prim.targets)
    for (const a of Object.values(t)) {
      const acc = gltf.accessors[a];
      ++kinds[acc.bufferView !== undefined ? 'dense' : acc.sparse ? 'sparse' : 'zero'];
    }
  console.log('target accessors ' + kinds.dense + ' dense, ' + kinds.sparse + ' sparse, ' +
              kinds.zero + ' zero');
  console.log('targetNames ' + targetNames.join(' '));
  console.log('mesh weights ' + mesh.weights.length + ', all zero ' + mesh.weights.every((w) => w === 0));
  console.log('animation ' + anim.name + ', channels ' + anim.channels.length + ', path ' +
              anim.channels[0].target.path + ', node ' + gltf.nodes[anim.channels[0].target.node].name +
              ', ' + sampler.interpolation);
  console.log('keys ' + times.length + ', weights ' + weights.length + ' = keys x targets ' +
              (weights.length === times.length * n));
  console.log('first times ' + times.slice(0, 3).map((t) => t.toFixed(6)).join(' ') +
              ', last ' + times.slice(-2).map((t) => t.toFixed(6)).join(' '));
} else if (what === 'weights') {
  const cols = names.split(',').map((nm) => {
    const k = targetNames.indexOf(nm);
    if (k < 0) fail('no morph target ' + nm);
    return k;
  });
  console.log(['time'].concat(names.split(',')).join(','));
  for (let t = 0; t < times.length; ++t)
    console.log([times[t]].concat(cols.map((k) => weights[t * n + k])).join(','));
} else {
  fail('say summary or weights');
}
