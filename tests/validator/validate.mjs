// Usage: node validate.mjs FILE... ; prints one JSON line per file and exits 1 if any file
// has errors or warnings (Delone's bar is 0 and 0).
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

let bad = 0;
for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const dir = path.dirname(file);
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    externalResourceFunction: (uri) =>
      readFile(path.join(dir, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const issues = report.issues;
  const messages = issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code}: ${m.message} (${m.pointer ?? ''})`);
  console.log(JSON.stringify({ file, errors: issues.numErrors, warnings: issues.numWarnings,
    vertices: report.info?.totalVertexCount, triangles: report.info?.totalTriangleCount, messages }));
  if (issues.numErrors > 0 || issues.numWarnings > 0) bad++;
}
process.exit(bad ? 1 : 0);
