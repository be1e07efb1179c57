// A table of bad requests per operation: status, problem code and JSON pointer, each body checked
// against the contract's Problem schema.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {startService, request, assertContract} from './lib/harness.mjs';

let svc;
before(async () => { svc = await startService({args: ['--max-body-bytes', '4096']}); });
after(async () => { await svc.stop(); });

const ID = '01ARZ3NDEKTSV4RRFFQ69G5FAV';  // a well-formed id nobody has
const cases = [
  // [method, url, pathTemplate, request options, status, code, pointer]
  ['POST', '/v1/reductions', '/v1/reductions', {body: {}}, 422, 'missing_field', '/record'],
  ['POST', '/v1/reductions', '/v1/reductions', {body: {record: {units: {time: 's', force: 'newton', torque: 'N m'}, time: [0, 1], fx: [0, 0], fy: [0, 0], mz: [0, 0], pulse: [0, 1]}}}, 422, 'invalid_value', '/record/units/force'],
  ['POST', '/v1/reductions', '/v1/reductions', {body: {record: {units: {time: 's', force: 'N', torque: 'N m'}, time: [0, 2, 1, 3], fx: [0, 0, 0, 0], fy: [0, 0, 0, 0], mz: [0, 0, 0, 0], pulse: [0, 1, 0, 1]}}}, 422, 'invalid_value', '/record/time/2'],
  ['POST', '/v1/identifications', '/v1/identifications', {body: {identification: {runs: []}}}, 422, 'missing_field', '/identification/baseline'],
  ['POST', '/v1/performance', '/v1/performance', {raw: '{"operating_point": '}, 400, 'invalid_json', ''],
  ['POST', '/v1/performance', '/v1/performance', {raw: ''}, 400, 'invalid_json', ''],
  ['POST', '/v1/performance', '/v1/performance', {body: []}, 422, 'wrong_type', ''],
  ['POST', '/v1/performance', '/v1/performance', {body: {operating_point: {rpm: -5}}}, 422, 'out_of_range', '/operating_point/rpm'],
  ['POST', '/v1/performance', '/v1/performance', {body: {operating_point: {rpm: '600'}}}, 422, 'wrong_type', '/operating_point/rpm'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {radius: 0.1}}}, 422, 'unknown_field', '/rotor/radius'],
  ['POST', '/v1/performance', '/v1/performance', {body: {hhc: [{harmonic: 3, amplitude_deg: 1, sine_deg: 1}]}}, 422, 'conflicting_fields', '/hhc/0/sine_deg'],
  ['POST', '/v1/performance', '/v1/performance', {body: {hhc: [{amplitude_deg: 1}]}}, 422, 'missing_field', '/hhc/0/harmonic'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {steps_per_revolution: 100000}}}, 422, 'out_of_range', '/model/steps_per_revolution'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'magic'}}}, 422, 'invalid_value', '/model/aerodynamics'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'dynamic_stall', dynamic_stall: {formulation: 'beddoes'}}}}, 422, 'invalid_value', '/model/dynamic_stall/formulation'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'dynamic_stall', dynamic_stall: {T_f0: 0}}}}, 422, 'out_of_range', '/model/dynamic_stall/T_f0'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {dynamic_stall: {formulation: 'hgm'}}}}, 422, 'conflicting_fields', '/model/dynamic_stall'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {vortex: {steps_per_revolution: 60}}}}, 422, 'conflicting_fields', '/model/vortex'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'vortex', inflow: 'uniform'}}}, 422, 'conflicting_fields', '/model/inflow'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'vortex', vortex: {steps_per_revolution: 100}}}}, 422, 'conflicting_fields', '/model/vortex/steps_per_revolution'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'vortex', vortex: {max_revolutions: 1000}}}}, 422, 'out_of_range', '/model/vortex/max_revolutions'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {aerodynamics: 'vortex', vortex: {steps_per_revolution: 360, max_revolutions: 24}}}}, 422, 'too_much_work', '/model/aerodynamics'],
  ['GET', `/v1/jobs/${ID}/flow/0.svg`, '/v1/jobs/{id}/flow/{frame}', {}, 404, 'not_found', undefined],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {table_angle: 'half_chord'}}}, 422, 'invalid_value', '/model/table_angle'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {aerofoil_reynolds: -5}}}, 422, 'out_of_range', '/rotor/aerofoil_reynolds'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {aerofoil: {format: 'csv', reynolds: 40000}}}}, 422, 'missing_field', '/rotor/aerofoil/text'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {aerofoil: {format: 'csv', text: '0,0,0.01\n180,0,0.02\n'}}}}, 422, 'missing_field', '/rotor/aerofoil/reynolds'],
  ['POST', '/v1/performance', '/v1/performance', {body: {operating_point: {pitch: {amplitude_deg: 80}}}}, 422, 'infeasible', '/operating_point/pitch/amplitude_deg'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {blade_mass_kg: -0.02}}}, 422, 'out_of_range', '/rotor/blade_mass_kg'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {cg_behind_pitch_axis_m: -2.5}}}, 422, 'out_of_range', '/rotor/cg_behind_pitch_axis_m'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {pitch_inertia_kg_m2: -1e-6}}}, 422, 'out_of_range', '/rotor/pitch_inertia_kg_m2'],
  ['POST', '/v1/performance', '/v1/performance', {body: {rotor: {blade_mass_kg: 0.04, cg_behind_pitch_axis_m: 0.02, pitch_inertia_kg_m2: 1e-6}}}, 422, 'out_of_range', '/rotor/pitch_inertia_kg_m2'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {hub_loads: 'inertial'}}}, 422, 'invalid_value', '/model/hub_loads'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {inflow: 'vortex'}}}, 422, 'invalid_value', '/model/inflow'],
  ['POST', '/v1/performance', '/v1/performance', {body: {model: {dmst_tubes: 0}}}, 422, 'out_of_range', '/model/dmst_tubes'],
  ['POST', '/v1/sensitivity', '/v1/sensitivity', {body: {rotor: {blade_mass_kg: -1}, sensitivity: {harmonics: [3]}}}, 422, 'out_of_range', '/rotor/blade_mass_kg'],
  ['POST', '/v1/performance', '/v1/performance', {raw: JSON.stringify({pad: 'x'.repeat(5000)})}, 413, 'payload_too_large', undefined],
  ['PUT', '/v1/performance', '/v1/performance', {}, 405, 'method_not_allowed', undefined],
  ['POST', '/v1/sensitivity', '/v1/sensitivity', {body: {sensitivity: {harmonics: [0]}}}, 422, 'out_of_range', '/sensitivity/harmonics/0'],
  ['POST', '/v1/sensitivity', '/v1/sensitivity', {body: {sensitivity: {scheme: 'guess'}}}, 422, 'invalid_value', '/sensitivity/scheme'],
  ['POST', '/v1/optimisations', '/v1/optimisations', {body: {optimisation: {method: 'newton'}}}, 422, 'invalid_value', '/optimisation/method'],
  ['POST', '/v1/optimisations', '/v1/optimisations', {body: {optimisation: {harmonics: 'three'}}}, 422, 'wrong_type', '/optimisation/harmonics'],
  ['POST', '/v1/optimisations', '/v1/optimisations', {raw: '[1,'}, 400, 'invalid_json', ''],
  ['POST', '/v1/sweeps', '/v1/sweeps', {body: {sweep: {phase_count: -1}}}, 422, 'out_of_range', '/sweep/phase_count'],
  ['POST', '/v1/sweeps', '/v1/sweeps', {body: {sweep: {speed: 1}}}, 422, 'unknown_field', '/sweep/speed'],
  ['POST', '/v1/cams', '/v1/cams', {body: {cam: {bearing_od_mm: -1}}}, 422, 'out_of_range', '/cam/bearing_od_mm'],
  ['POST', '/v1/cams', '/v1/cams', {body: {cam: {colour: 'red'}}}, 422, 'unknown_field', '/cam/colour'],
  ['POST', '/v1/cams', '/v1/cams', {body: {cam: {allowable_contact_pressure_mpa: -40}}}, 422, 'out_of_range', '/cam/allowable_contact_pressure_mpa'],
  ['POST', '/v1/cams', '/v1/cams', {body: {cam: {bearing_load_rating_n: 0}}}, 422, 'out_of_range', '/cam/bearing_load_rating_n'],
  ['POST', '/v1/cams', '/v1/cams', {body: {cam: {allowable_contact_pressure_mpa: 0.5}}}, 422, 'infeasible', '/cam'],
  ['POST', '/v1/cams', '/v1/cams', {body: {cam: {pressure_angle_limit_deg: 5}}}, 422, 'infeasible', '/cam'],
  ['POST', '/v1/cams', '/v1/cams', {raw: 'not json'}, 400, 'invalid_json', ''],
  ['POST', '/v1/cam-previews', '/v1/cam-previews', {body: {cam: {clearance_mm: 'wide'}}}, 422, 'wrong_type', '/cam/clearance_mm'],
  ['GET', '/v1/cams?limit=0', '/v1/cams', {}, 400, 'invalid_parameter', undefined],
  ['GET', '/v1/cams?limit=abc', '/v1/cams', {}, 400, 'invalid_parameter', undefined],
  ['GET', '/v1/cams?cursor=../../etc', '/v1/cams', {}, 400, 'invalid_parameter', undefined],
  ['GET', '/v1/cams?page=2', '/v1/cams', {}, 400, 'invalid_parameter', undefined],
  ['GET', '/v1/cams/' + ID, '/v1/cams/{id}', {}, 404, 'not_found', undefined],
  ['GET', '/v1/cams/not-an-id', '/v1/cams/{id}', {}, 400, 'invalid_id', undefined],
  ['GET', '/v1/cams/..%2F..%2Fcyclo.db', '/v1/cams/{id}', {}, 404, 'not_found', undefined],  // decodes to more segments: no route
  ['GET', `/v1/cams/${ID}/cam.stl`, '/v1/cams/{id}/cam.stl', {}, 404, 'not_found', undefined],
  ['GET', '/v1/cams/x%00y/cam.dxf', '/v1/cams/{id}/cam.dxf', {}, 400, 'invalid_id', undefined],
  ['GET', `/v1/cams/${ID.toLowerCase()}/preview.svg`, '/v1/cams/{id}/preview.svg', {}, 400, 'invalid_id', undefined],
  ['GET', '/v1/jobs/' + ID, '/v1/jobs/{id}', {}, 404, 'not_found', undefined],
  ['GET', '/v1/jobs/12345', '/v1/jobs/{id}', {}, 400, 'invalid_id', undefined],
  ['DELETE', '/v1/jobs/' + ID, '/v1/jobs/{id}', {}, 404, 'not_found', undefined],
  ['POST', `/v1/jobs/${ID}/cancel`, '/v1/jobs/{id}/cancel', {}, 404, 'not_found', undefined],
];

for (const [method, url, tpl, opts, status, code, pointer] of cases) {
  test(`${method} ${url.slice(0, 60)} ${opts.raw !== undefined ? 'raw ' + JSON.stringify(opts.raw.slice(0, 20)) : JSON.stringify(opts.body ?? '')} -> ${status} ${code}`, async () => {
    const r = await request(svc.base, method, url, opts);
    assert.equal(r.status, status, r.text);
    assert.equal(r.headers.get('content-type'), 'application/problem+json');
    assert.equal(r.json.status, status);
    assert.equal(r.json.code, code);
    if (pointer !== undefined) assert.equal(r.json.pointer, pointer, r.text);
    if (status === 405) assert.equal(r.headers.get('allow'), 'POST');
    if (code === 'infeasible' && url.startsWith('/v1/cams')) {
      assert.equal(r.json.report.passed, false);
      assert.ok(r.json.report.failed.length > 0);
    }
    if (!['PUT'].includes(method)) assertContract(method, tpl, r);
  });
}

// The HHC and reduction options' own checks (the core's, once): a 422 at the field itself, the given value as
// sent, in the request's degrees (the core holds radians).
test('the options the core checks answer at their field, the given value in degrees', async () => {
  const rows = [
    ['/v1/optimisations', {optimisation: {max_amplitude_deg: -3}}, '/optimisation/max_amplitude_deg', '-3'],
    ['/v1/optimisations', {optimisation: {harmonics: [3, 5], max_amplitude_deg: [2, -0.5]}}, '/optimisation/max_amplitude_deg/1', '-0.5'],
    ['/v1/optimisations', {optimisation: {constraints: {max_abs_pitch_deg: -20}}}, '/optimisation/constraints/max_abs_pitch_deg', '-20'],
    ['/v1/optimisations', {optimisation: {perturbation_deg: -1}}, '/optimisation/perturbation_deg', '-1'],
    ['/v1/optimisations', {optimisation: {input_weight_per_deg2: -0.5}}, '/optimisation/input_weight_per_deg2', '-0.5'],
    ['/v1/campaign-simulations', {controller: {max_amplitude_deg: -4}}, '/controller/max_amplitude_deg', '-4'],
    ['/v1/campaign-simulations', {controller: {max_step_deg: -0.25}}, '/controller/max_step_deg', '-0.25'],
    ['/v1/campaign-simulations', {controller: {target_reduction_j: 1}}, '/controller/target_reduction_j', '1'],
    ['/v1/campaign-simulations', {start: {strategy: 'perturbations', perturbation_deg: -2}}, '/start/perturbation_deg', '-2'],
    ['/v1/campaign-simulations', {rig: {cam_error_deg: -0.1}}, '/rig/cam_error_deg', '-0.1'],
    ['/v1/campaign-simulations', {seeds: {count: 0}}, '/seeds/count', '0'],
    ['/v1/sensitivity', {sensitivity: {perturbation_deg: -0.5}}, '/sensitivity/perturbation_deg', '-0.5'],
    ['/v1/sensitivity', {sensitivity: {harmonics: [3, 0]}}, '/sensitivity/harmonics/1', '0'],
    ['/v1/sweeps', {sweep: {amplitudes_deg: {min: -1.5}}}, '/sweep/amplitudes_deg/min', '-1.5'],
    ['/v1/sweeps', {sweep: {amplitudes_deg: {min: 5, max: 2.5}}}, '/sweep/amplitudes_deg/max', '2.5'],
    ['/v1/sweeps', {sweep: {amplitudes_deg: {min: 2, max: 2, count: 3}}}, '/sweep/amplitudes_deg/count', '3'],
    ['/v1/sweeps', {sweep: {harmonics: [3, 5, 3]}}, '/sweep/harmonics/2', '3 (repeated)', 'invalid_value'],
  ];
  for (const [url, body, pointer, got, code = 'out_of_range'] of rows) {
    const r = await request(svc.base, 'POST', url, {body});
    assert.equal(r.status, 422, `${url} ${JSON.stringify(body)}: ${r.text}`);
    assert.equal(r.json.code, code, r.text);
    assert.equal(r.json.pointer, pointer, r.text);
    assert.equal(r.json.errors[0].got, got, r.text);
    assertContract('POST', url, r);
  }
});

test('a bad inline aerofoil table is a 422 naming the line; nothing is computed', async () => {
  const bad = [
    ['alpha_deg,cl,cd\n-180,0,0.02\n0,0.1,0.01\n-10,0,0.02\n180,0,0.02\n', /line [0-9]+/],   // unsorted, gap
    ['alpha_deg,cl,cd\n0,0,0.01\n5,nan,0.02\n', /line 3/],                                      // NaN
    ['alpha_deg,cl,cd\n0,0,0.01\n', /line [0-9]+|fewer|2 /],                                      // one row
  ];
  for (const [text, where] of bad) {
    const r = await request(svc.base, 'POST', '/v1/performance', {body: {rotor: {aerofoil: {format: 'csv', reynolds: 40000, text}},
      model: {aerodynamics: 'quasi_steady_table'}}});
    assert.equal(r.status, 422, r.text);
    assert.equal(r.json.code, 'invalid_value');
    assert.equal(r.json.pointer, '/rotor/aerofoil/text');
    assert.match(r.json.detail ?? r.json.message ?? r.text, where, r.text);
    assertContract('POST', '/v1/performance', r);
  }
  const dat = await request(svc.base, 'POST', '/v1/performance', {body: {rotor: {aerofoil: {format: 'aerodyn', text: '! nothing\n1 InterpOrd\n'}},
    model: {aerodynamics: 'dynamic_stall'}}});
  assert.equal(dat.status, 422, dat.text);
  assert.equal(dat.json.pointer, '/rotor/aerofoil/text');
  assert.match(dat.text, /line [0-9]+/);
});

test('unknown paths are 404 problems; nothing is served from the file system', async () => {
  for (const u of ['/nope', '/../cyclo.db', '/data/cyclo.db', '/v1', '/v1/cams/']) {
    const r = await request(svc.base, 'GET', u);
    assert.equal(r.status, 404, u);
    assert.equal(r.json.code, 'not_found');
  }
});

test('a burst of garbage bodies gets 400s and the server keeps serving', async () => {
  for (let i = 0; i < 20; ++i) {
    const r = await request(svc.base, 'POST', '/v1/performance', {raw: '\u0000'.repeat(i)});
    assert.equal(r.status, 400);
  }
  const h = await request(svc.base, 'GET', '/healthz');
  assert.equal(h.status, 200);
});
