openapi: 3.1.0
info:
  title: cyclo
  version: 0.1.0
  summary: Cycloidal-rotor performance, hub vibration, HHC optimisation and cam generation.
  description: |
    cyclo predicts a hovering cycloidal rotor's mean performance and hub vibration with a reduced-order
    unsteady blade-element model (uniform momentum inflow, Wagner/Leishman-Beddoes indicial attached-flow
    aerodynamics), finds higher-harmonic pitch inputs (HHC) that cancel the vibration, and turns the pitch
    schedule into a face-cam groove for selective laser sintering.

    Conventions (MODEL.md): X side force, Y lift, Z rotor axis; the rotor turns counter-clockwise seen from
    +Z; azimuth psi from +X towards +Y. Angles are degrees, speed RPM, cam geometry millimetres, everything
    else SI; every field name carries its unit where it is not SI-obvious. Coefficients use the rotor
    planform area A_R = 2 R S and the tip speed omega R. Harmonics f = mean + sum amplitude cos(n psi - phase),
    with sine = (2/N) sum f sin(n psi) and cosine = (2/N) sum f cos(n psi).

    Every request member is optional; what is absent takes the default of the University of Bath rig.
    Unknown members, wrong types, out-of-range values and invalid JSON are rejected with an Error naming the
    field by JSON pointer, what was expected and what was given.

    Work limits (cyclo-service flags, defaults in brackets; a request above one gets 422 out_of_range naming
    the field): model.steps_per_revolution (--max-steps-per-revolution, 3600), any harmonic number or
    model.harmonics (--max-harmonic, 64), HHC inputs per request (--max-hhc-inputs, 16), sensitivity harmonics
    (32), optimisation harmonics (8), Ipopt iterations (1000), NLopt evaluations (20000), sweep harmonics (32),
    sweep grid points, harmonics x amplitudes x phases (--max-sweep-points, 100000), request body
    (--max-body-bytes, 16 MiB: 413), JSON nesting (64 levels: 400 too_deep with `limit`), numbers (beyond the
    range of a double, or subnormal: 422 out_of_range naming the field). Concurrency: --threads requests
    compute at once, --max-queue more may wait (then 503 overloaded with Retry-After); --max-queue jobs may
    wait (then 429 too_many_jobs).

    Compute budget: a synchronous request's model work stops at --request-deadline-s (30 s, counted from
    its compute slot) or past --request-max-evaluations model evaluations (5000), and when its client
    closes the connection; a stopped request is 422 too_much_work saying what to do (optimisations and
    sensitivities run as jobs with `Prefer: respond-async`, within --job-deadline-s, 3600 s, as do sweeps).
    Output: a cam of more than --max-cam-triangles (75000) or --max-cam-bytes (5 MiB) is 422
    output_too_large. Storage: a write past --store-quota-bytes (2 GiB) is 507 store_full. Connections:
    a request's head must arrive within --header-timeout-s (10 s), the whole request within
    --read-timeout-s (60 s), else 408 request_timeout; one client address may hold
    --max-connections-per-address (16) connections, else 503 too_many_connections; /healthz answers even
    while every connection worker is held. A body on a JSON operation must be `application/json` (415).
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
paths:
  /v1/performance:
    post:
      operationId: performance
      summary: Mean performance and hub-load harmonics of one operating point
      description: |
        The same document as `cyclo performance`. With `Prefer: respond-async` it runs as a job (202; the job's
        result is this document, its progress per revolution of the vortex model's march, and a cancel stops
        the march within a revolution). A vortex-model request whose estimated CPU time passes the synchronous
        deadline is refused up front (422 too_much_work, advising the job). Example of the vortex model with
        small settings and flow pictures:

            {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
             "model": {"aerodynamics": "vortex", "time_history": true,
                       "vortex": {"steps_per_revolution": 60, "min_revolutions": 6, "max_revolutions": 6,
                                  "flow_frames": 4}}}
      parameters:
        - {$ref: '#/components/parameters/PreferAsync'}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/PerformanceRequest'}
            example: {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}}
      responses:
        '200':
          description: The converged periodic solution.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/PerformanceResponse'}
        '202': {$ref: '#/components/responses/JobAccepted'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/sensitivity:
    post:
      operationId: sensitivity
      summary: HHC sensitivity matrix T = dz/du (per degree of input)
      description: |
        The same document as `cyclo sensitivity`: the performance request plus an optional `sensitivity`
        member. One row per vibration-vector entry, one column per input (`3s`, `3c`, ...), by forward or
        central differences of the converged model or exactly (forward-mode derivatives through the model and
        the implicit function theorem on the inflow fixed point). The default, harmonics 1..16, is the 32-column
        layout of the thesis figure 8.3.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/SensitivityRequest'}
            example: {sensitivity: {harmonics: [3, 5], scheme: exact}}
      parameters:
        - {$ref: '#/components/parameters/PreferAsync'}
      responses:
        '200':
          description: The matrix and the baseline it was taken at.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SensitivityResponse'}
        '202': {$ref: '#/components/responses/JobAccepted'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/optimisations:
    post:
      operationId: optimisation
      summary: HHC inputs that minimise hub vibration (single step, Ipopt or NLopt)
      description: |
        The same document as `cyclo optimise`: the performance request plus an optional `optimisation` member.
        Minimises J = U^T Wz U + u^T Wu u, U = z_ref - z(u), over the sine and cosine inputs of the chosen
        harmonics, subject to the amplitude limits and optional constraints (MODEL.md 8). A solver that stops
        early, finds no feasible point or fails still answers 200: see `status`. A synchronous request may
        run --request-max-evaluations model evaluations (max_evaluations, or Ipopt's max_iterations, above
        it: 422 too_much_work at once) within --request-deadline-s; with `Prefer: respond-async` the same
        request runs as a job (202) within --job-deadline-s.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/OptimisationRequest'}
            example: {optimisation: {method: ipopt, harmonics: [3], constraints: {min_thrust_ratio: 1.0}}}
      parameters:
        - {$ref: '#/components/parameters/PreferAsync'}
      responses:
        '200':
          description: The optimisation result, baseline and optimised states side by side.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/OptimisationResponse'}
        '202': {$ref: '#/components/responses/JobAccepted'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/sweeps:
    post:
      operationId: sweep
      summary: Amplitude x phase sweep of single HHC harmonics (asynchronous job)
      description: |
        The same document as `cyclo sweep`: the performance request plus an optional `sweep` member. The request
        is validated at once (400/422 as for the other operations); the grid then runs as a job, which reports
        progress and can be cancelled. The finished job's result is a `SweepResult` (the document `cyclo sweep`
        prints); a cancelled job's result holds the points finished before the cancellation.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/SweepRequest'}
            example: {sweep: {harmonics: [3, 5], amplitudes_deg: {min: 0, max: 6, count: 13}, phase_count: 24}}
      responses:
        '202':
          description: Accepted; the job resource (its `result`, once finished, is a SweepResult).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
          headers:
            Location: {description: 'The job: /v1/jobs/ID.', schema: {type: string}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/TooManyJobs'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/campaign-simulations:
    post:
      operationId: campaignSimulation
      summary: Simulated closed-loop HHC campaigns (asynchronous job)
      description: |
        The same document as `cyclo simulate-campaign`: a plant (a performance request), a controller model (the
        plant's document with the members given changed, a JSON merge patch; absent: the plant), the rig (noise
        per z entry in z units, cam error, an uncorrected gain per sine-cosine pair of z), the start, the
        controller's settings and the seeds. Validated at once (400/422 with the field's pointer: a forgetting
        factor outside (0, 1], a negative noise, an unknown strategy); the campaigns then run as a job, which
        reports progress and can be cancelled. The finished job's result is a `CampaignSimulationResult`.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CampaignSimulationRequest'}
            example:
              plant: {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}}
              controller_model: {model: {apparent_mass: false}}
              rig: {measurement_sd: 0.00067, cam_error_deg: 0.1}
              controller: {identification: kalman, harmonics: [3]}
              seeds: {first: 1, count: 20}
      responses:
        '202':
          description: Accepted; the job resource (its `result`, once finished, is a CampaignSimulationResult).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
          headers:
            Location: {description: 'The job: /v1/jobs/ID.', schema: {type: string}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '429': {$ref: '#/components/responses/TooManyJobs'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/jobs/{id}:
    parameters:
      - {$ref: '#/components/parameters/JobId'}
    get:
      operationId: getJob
      summary: State, progress and (once finished) the result of a job
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The job.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
    delete:
      operationId: cancelJob
      summary: Cancel a job (the same as POST .../cancel)
      security: [{}, {bearer: []}]
      responses:
        '202': {$ref: '#/components/responses/JobCancelling'}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '409': {$ref: '#/components/responses/JobFinished'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/jobs/{id}/flow/{frame}:
    parameters:
      - {$ref: '#/components/parameters/JobId'}
      - name: frame
        in: path
        required: true
        description: 'A frame number and .svg: 0.svg .. (flow.frames - 1).svg.'
        schema: {type: string, pattern: '^[0-9]{1,4}\.svg$'}
    get:
      operationId: getJobFlowFrame
      summary: One flow picture of a finished vortex-model performance job
      description: The frames a performance job with `model.vortex.flow_frames` drew (its result's `flow.links`).
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The frame.
          content:
            image/svg+xml:
              schema: {type: string}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/jobs/{id}/cancel:
    parameters:
      - {$ref: '#/components/parameters/JobId'}
    post:
      operationId: cancelJobPost
      summary: Cancel a job
      description: A queued job ends as cancelled at once; a running one stops at its next point and ends as cancelled with the points it finished.
      security: [{}, {bearer: []}]
      responses:
        '202': {$ref: '#/components/responses/JobCancelling'}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '409': {$ref: '#/components/responses/JobFinished'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams:
    post:
      operationId: createCam
      summary: Generate, check and store a cam
      description: |
        The same document as `cyclo cam`. The cam is generated, checked and stored in one transaction; the
        201 comes only after the commit. A cam that fails a manufacturability check gives 422 with code
        infeasible, pointer /cam and the check report (unless "cam": {"draft": true}). Optional "label" and
        "notes" are stored with the cam as its metadata: they are not part of the request that is cut, stored
        and hashed (the 3MF's request hash is that of the request without them), and PATCH edits them later.
        A bad label or notes is 422 at /label or /notes and stores nothing.
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CamRequest'}
            example: {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}, hhc: [{harmonic: 3, amplitude_deg: 2, phase_deg: 10}], cam: {bearing_od_mm: 10}, label: '3/Rev 2 deg at 10 deg, rig A'}
      responses:
        '201':
          description: Stored; Location names the cam.
          headers:
            Location: {description: 'The cam: /v1/cams/ID.', schema: {type: string}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Cam'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
    get:
      operationId: listCams
      summary: Stored cams, newest first, a page at a time
      security: [{}, {bearer: []}]
      parameters:
        - {name: limit, in: query, description: Items per page., schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: cursor, in: query, description: The next_cursor of the previous page., schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}}
      responses:
        '200':
          description: One page.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CamList'}
        '400': {$ref: '#/components/responses/InvalidParameter'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cam-previews:
    post:
      operationId: previewCam
      summary: Generate a cam as a draft without storing it (the web form's groove preview)
      description: The cam request with "cam.draft" forced to true; checks are reported in the manifest, not enforced, and nothing is stored. A "label" and "notes" are checked as for an order and otherwise ignored.
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CamRequest'}
      responses:
        '200':
          description: The manifest and the two SVG drawings.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CamPreview'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams/{id}:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCam
      summary: A stored cam's manifest (checks and predicted performance) and links to its files
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The cam.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Cam'}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
    delete:
      operationId: deleteCam
      summary: Delete a stored cam and its files, freeing its room in the store quota
      description: |
        Needs the write scope when tokens are configured. A cam that a campaign run names is part of that
        campaign's record and stays: 409 cam_in_use names the run to delete first.
      security: [{}, {bearer: []}]
      responses:
        '204': {description: Deleted.}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '409':
          description: A campaign run names this cam. Code cam_in_use.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '503': {$ref: '#/components/responses/Overloaded'}
    patch:
      operationId: editCamLabel
      summary: Edit a stored cam's label and notes
      description: |
        Access as for DELETE (the write scope when tokens are configured). Only "label" and "notes": the cam's
        request, files and manifest never change. A member absent stays as it is; null or "" clears it. A bad
        member is 422 and changes nothing.
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CamLabelEdit'}
            example: {label: '3/Rev 2.15 deg at 9.1 deg, rig A', notes: "printed 2 Dec\nshimmed 0.1 mm"}
      responses:
        '200':
          description: The cam, with its new label and notes.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Cam'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/cams/{id}/cam.stl:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCamStl
      summary: The cam solid, binary STL in millimetres (attachment)
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: 84 + 50 x triangles bytes.
          headers:
            Content-Disposition: {schema: {type: string}, description: attachment; filename="cam-ID-cam.stl"}
          content:
            model/stl:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams/{id}/cam.3mf:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCam3mf
      summary: The cam solid as a 3MF package in millimetres (attachment)
      description: |
        The STL's mesh (the same triangles over shared vertices) as a 3MF package: one mesh object, unit
        millimeter, base material PA12, named after the cam; metadata Title, Designer, Application, CreationDate
        (the stored cam's created_at) and a Description whose key=value lines give material, units,
        request_id (the cam's id), request_sha256 and triangles; the part number is the cam's id. Stored with
        the cam and counted in its files (--max-cam-bytes) and the store's quota. A draft whose outlines cross has
        no mesh and so no 3MF, nor has a cam stored before the service kept 3MF files: 404 saying which (the
        cam's links then have no 3mf).
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: A zip (Open Packaging Conventions) holding 3D/3dmodel.model.
          headers:
            Content-Disposition: {schema: {type: string}, description: attachment; filename="cam-ID-cam.3mf"}
          content:
            model/3mf:
              schema: {type: string, format: binary}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams/{id}/cam.dxf:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCamDxf
      summary: The cam drawing, DXF R2000 in millimetres (attachment)
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The drawing.
          headers:
            Content-Disposition: {schema: {type: string}, description: attachment; filename="cam-ID-cam.dxf"}
          content:
            image/vnd.dxf:
              schema: {type: string}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams/{id}/preview.svg:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCamPreview
      summary: The cam's plan view, SVG (inline)
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The drawing.
          headers:
            Content-Disposition: {schema: {type: string}, description: inline; filename="cam-ID-preview.svg"}
          content:
            image/svg+xml:
              schema: {type: string}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams/{id}/departure.svg:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCamDeparture
      summary: Radial departure of the groove from the baseline circle against azimuth, SVG (inline)
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The plot.
          headers:
            Content-Disposition: {schema: {type: string}, description: inline; filename="cam-ID-departure.svg"}
          content:
            image/svg+xml:
              schema: {type: string}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/cams/{id}/loads.svg:
    parameters:
      - {$ref: '#/components/parameters/CamId'}
    get:
      operationId: getCamLoads
      summary: M_pin, the groove force by wall and the contact pressure against azimuth, SVG (inline)
      description: |
        Drawn from the stored manifest's `loads` (the plot is not stored): the same SVG as `cyclo cam` writes as
        loads.svg. A cam whose manifest has no loads (stored before cams carried them) is 404 saying so.
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The plot.
          headers:
            Content-Disposition: {schema: {type: string}, description: inline; filename="cam-ID-loads.svg"}
          content:
            image/svg+xml:
              schema: {type: string}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /healthz:
    get:
      operationId: health
      summary: Readiness (always open) - serving, and the store answering
      description: |
        503 with `"status": "unavailable"` while the store cannot be reached (PostgreSQL down or restarting): a
        balancer or a readiness probe sends nothing to this replica then. A liveness probe asks /livez instead.
      security: []
      responses:
        '200':
          description: Serving.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503':
          description: |
            The store cannot be reached (`"status": "unavailable"`, with the reason), or the service is overloaded
            (a problem document, as for every operation). Retry after the Retry-After seconds.
          headers:
            Retry-After: {description: Seconds., schema: {type: integer}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/HealthUnavailable'}
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
  /livez:
    get:
      operationId: liveness
      summary: Liveness (always open) - the process answers, whatever the store does
      description: |
        Never touches the store, so a database outage does not make a liveness probe restart every replica.
      security: []
      responses:
        '200':
          description: The process is alive.
          content:
            application/json:
              schema:
                type: object
                required: [status, uptime_s]
                additionalProperties: false
                properties:
                  status: {type: string, const: ok}
                  uptime_s: {type: number}
        '400': {$ref: '#/components/responses/BadRequest'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus text exposition (a read operation for access control)
      description: |
        cyclo_http_requests_total{route,method,status}, cyclo_http_request_duration_seconds{route} (histogram),
        cyclo_model_evaluations_total{operation}, cyclo_jobs{state}, cyclo_compute_slots_busy,
        cyclo_compute_slots, cyclo_compute_queue_depth, cyclo_cams_stored.
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: Metrics, text format 0.0.4.
          content:
            text/plain:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /openapi.yaml:
    get:
      operationId: contract
      summary: This document (compiled into the binary; always open)
      security: []
      responses:
        '200':
          description: OpenAPI 3.1.
          content:
            application/yaml:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /:
    get:
      operationId: webForm
      summary: The web form for ordering a cam (HTML, always open; its scripts and style are /common.js, /app.js and /style.css)
      security: []
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /campaigns:
    get:
      operationId: campaignPage
      summary: The campaign page (HTML, always open; its scripts are /common.js and /campaigns.js)
      security: []
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/reductions:
    post:
      operationId: reduction
      summary: Reduce a measured force-torque record to phase-averaged harmonics
      description: |
        The same document as `cyclo reduce` (thesis 4.3-4.6). Revolutions from the once-per-revolution pulse
        or an encoder angle; each resampled onto the azimuth grid, phase-averaged; harmonics of Fx, Fy and Mz
        with 95 % half-widths (1.96 sigma / sqrt(N) over revolutions); tare records before and after
        subtracted, interpolated in time, their drift reported; coefficients with the measured air; with
        transfer functions per axis, corrected harmonics G_n = F_n / H(n f_rev). Units must be stated. Records
        larger than the body limit (default 16 MiB) need `--max-body-bytes`.
        A record sampled at fewer than 4 samples per period of the highest harmonic of z (vibration_harmonics x
        blade count, 16/Rev by default) at its measured speed is refused: 422 out_of_range at /record/time (or
        /record/csv), naming the rate found and the rate needed.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ReductionRequest'}
      responses:
        '200':
          description: The reduced record.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ReductionResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/identifications:
    post:
      operationId: identification
      summary: Identify the sensitivity matrix from measured perturbation runs; solve the single step
      description: |
        The same document as `cyclo identify` (thesis 8.4.4): least squares on z_r - z_0 = T u_r over the runs,
        with residuals and the input matrix's condition number (too few or collinear perturbations are an
        `infeasible` error at /identification/runs); the model's exact matrix beside it; the single-step inputs
        u = T^+ (z_ref - z_0) on the identified matrix, its prediction, and the model's answer at those inputs.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/IdentificationRequest'}
      responses:
        '200':
          description: The identified matrix and the single step.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/IdentificationResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/campaigns:
    post:
      operationId: createCampaign
      summary: Create a stored campaign (the rotor, operating point, air and model a rig campaign runs at)
      description: |
        The experimental loop of thesis 8.4.4 as a stored resource: a campaign holds the case (a performance
        request without hhc; errors point under /case) and the harmonics it identifies (default [3]). Runs
        are added to it, the sensitivity matrix is identified from them, and the next cam ordered.
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CampaignRequest'}
            example: {name: 'rig, 600 RPM', case: {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}}, harmonics: [3]}
      responses:
        '201':
          description: Stored; Location names the campaign.
          headers:
            Location: {description: 'The campaign: /v1/campaigns/ID.', schema: {type: string}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Campaign'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
    get:
      operationId: listCampaigns
      summary: Stored campaigns, newest first, a page at a time
      security: [{}, {bearer: []}]
      parameters:
        - {name: limit, in: query, description: Items per page., schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: cursor, in: query, description: The next_cursor of the previous page., schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}}
      responses:
        '200':
          description: One page.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CampaignList'}
        '400': {$ref: '#/components/responses/InvalidParameter'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/campaigns/{id}:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
    get:
      operationId: getCampaign
      summary: A campaign with its runs, each run's measured vibration beside the model's at the run's inputs
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The campaign and its runs, oldest first.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CampaignDetail'}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/campaigns/{id}/runs:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
    post:
      operationId: addCampaignRun
      summary: Add a measured run (its inputs and either its vibration vector or a record to reduce)
      description: |
        A run states its kind (baseline, perturbation, optimum, other), the HHC inputs it ran with (pointers
        /hhc/...), optionally the stored cam it used, and either `vibration` (the measured z, in the model's
        labels; j and v are recomputed from z) or `reduction` (a ReductionRequest: the service reduces it as POST /v1/reductions does, with
        the campaign's rotor and air where the request gives none, and stores the reduction with the run;
        errors point under /reduction, e.g. /reduction/record/time/17). The run is stored in one transaction
        after everything has been checked; a rejected run leaves nothing behind.

        A reduced record is checked for plausibility against the campaign before anything is stored:
        - speed: the record's mean speed must be within 5 % of the campaign's rpm, else 422 invalid_value at
          /reduction/record/units/time naming both speeds and the likely cause (a record in seconds labelled
          "ms" reads 1000 times too fast);
        - sample rate: at least 4 samples per period of the highest harmonic of z (vibration_harmonics x blade
          count, 16/Rev by default) at the measured speed, else 422 out_of_range at /reduction/record/time (as
          for every reduction, POST /v1/reductions);
        - force: a mean thrust outside 1/3 to 3 times the model's mean thrust at the run's inputs is stored,
          with a warning in the answer's `warnings` (implausible_force).
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CampaignRunRequest'}
      responses:
        '201':
          description: Stored; the run with the model's vibration at its inputs.
          headers:
            Location: {description: 'The run: /v1/campaigns/ID/runs/RUN_ID.', schema: {type: string}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CampaignRun'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/campaigns/{id}/identification:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
    post:
      operationId: identifyCampaign
      summary: Identify the sensitivity matrix from the campaign's runs, solve the single step, optionally order its cam
      description: |
        Builds the identification request of POST /v1/identifications from the campaign: its case, its
        harmonics, the one baseline run (none, or more than one, is 422 with pointer /runs or /runs/i, the
        campaign document's run index) and every perturbation run. Errors about a run point at it (/runs/i/...).
        With "order_cam": true the single-step inputs are cut as POST /v1/cams would (options in "cam"),
        stored, and returned as `cam`. Every answer carries `mass_moment`: the blade's m x_g identified from all
        the runs (issue 13); with "mass_moment": "identified" the model side uses it.

        A campaign with a controller (PUT /v1/campaigns/{id}/controller) answers a `CampaignControllerStep`
        instead: its runs replayed in order through the closed-loop controller (the baseline first, perturbation
        runs as perturbations, optimum and other runs as control runs; no perturbation runs are needed when it
        starts from the model's matrix), the estimate, and the next input with the predicted J and its standard
        deviation from the estimator's covariance. With "order_cam" the next input's cam is ordered (listed with
        kind single_step).
      security: [{}, {bearer: []}]
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CampaignIdentificationRequest'}
      responses:
        '200':
          description: The identification and, when ordered, the cam.
          content:
            application/json:
              schema:
                oneOf:
                  - {$ref: '#/components/schemas/CampaignIdentification'}
                  - {$ref: '#/components/schemas/CampaignControllerStep'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/campaigns/{id}/controller:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
    put:
      operationId: setCampaignController
      summary: Drive the campaign's identification by the closed-loop controller
      description: |
        Stores the controller's settings with the campaign (checked against its case and harmonics; a bad member
        is 422 at its pointer and stores nothing). Its identification then runs the controller (see POST
        .../identification). Answers the campaign.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CampaignController'}
            example: {identification: kalman, start: model_matrix, measurement_sd: 0.0001}
      responses:
        '200':
          description: The campaign with its controller.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Campaign'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
    delete:
      operationId: clearCampaignController
      summary: Back to the batch identification (the default)
      responses:
        '204': {description: The controller is removed; the runs stay.}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/campaigns/{id}/perturbation-cams:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
    post:
      operationId: orderPerturbationCams
      summary: Order the sine and cosine perturbation cams of one harmonic at several amplitudes
      description: |
        For each amplitude a, two cams: the campaign's case with hhc [{harmonic, sine_deg: a}] and with
        [{harmonic, cosine_deg: a}]. Every cam is generated and checked first, then all are stored in one
        transaction (a failing check stores none: 422 infeasible, pointer /cam, with the report).
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/PerturbationCamsRequest'}
            example: {harmonic: 3, amplitudes_deg: [3, 6], cam: {bearing_od_mm: 10}}
      responses:
        '201':
          description: Stored; the cams in order (sine then cosine, per amplitude).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/PerturbationCams'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/campaigns/{id}/confirmation-cams:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
    post:
      operationId: orderConfirmationCams
      summary: Order cams at several amplitudes of one harmonic at constant phase, around the optimum
      description: |
        The thesis's confirmation of an experimental optimum (8.4.4): "cams at varying HHC input amplitude at
        constant phase on either side of the calculated optimum amplitude". For each amplitude A, the
        campaign's case with hhc [{harmonic, amplitude_deg: A, phase_deg}] (phase_deg is the single step's).
        Their runs, added as kind other or optimum, show measured J against amplitude next to the model's.
        Generated and checked first, stored in one transaction (a failing check stores none).
      security: [{}, {bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ConfirmationCamsRequest'}
            example: {harmonic: 3, phase_deg: 9.12, amplitudes_deg: [1.2, 1.7, 2.2, 2.7, 3.2], cam: {bearing_od_mm: 10}}
      responses:
        '201':
          description: Stored; the cams in the order of amplitudes_deg.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ConfirmationCams'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
  /v1/campaigns/{id}/runs/{run_id}:
    parameters:
      - {$ref: '#/components/parameters/CampaignId'}
      - {name: run_id, in: path, required: true, description: A run id (ULID)., schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}}
    get:
      operationId: getCampaignRun
      summary: One run with its stored reduction (null when the run was posted as a vibration vector)
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The run.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CampaignRunDetail'}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
    delete:
      operationId: deleteCampaignRun
      summary: Remove a run posted by mistake (the wrong kind, a second baseline, a bad record)
      description: The run is gone from the campaign and from its identification; the cams it names stay stored.
      security: [{}, {bearer: []}]
      responses:
        '204': {description: Removed.}
        '400': {$ref: '#/components/responses/InvalidId'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/calibrations:
    post:
      operationId: createCalibration
      summary: Store the rig's transfer functions under a name (tables, or computed from shaker records)
      description: |
        Dynamic calibration of the test rig (thesis 4.5), the same document `cyclo calibrate` resolves: per
        axis a table (frequency, magnitude, phase) or shaker records (input and output force per test
        frequency, each phase-averaged over whole excitation periods; the single-frequency ratio). Stored as
        tables under `name`, which reductions and campaigns then give as `"calibration": "NAME"`. A stored
        calibration never changes (a run's correction can always be traced to it), so a name already taken is
        409 name_taken: store a recalibration under a new name. Shaker records larger than the body limit
        (default 16 MiB) need `--max-body-bytes`.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CalibrationRequest'}
            example:
              name: rig-a-2026-12-14
              description: balance re-mounted; table from the shaker test of 12 Dec
              fx: {points: [{frequency_hz: 0, magnitude: 1, phase_deg: 0}, {frequency_hz: 200, magnitude: 1.3, phase_deg: -25}]}
              fy: {points: [{frequency_hz: 0, magnitude: 1, phase_deg: 0}, {frequency_hz: 200, magnitude: 1.2, phase_deg: -20}]}
      responses:
        '201':
          description: Stored; Location names it.
          headers:
            Location: {description: 'The calibration: /v1/calibrations/NAME.', schema: {type: string}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Calibration'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '409':
          description: A calibration of that name is stored already. Code name_taken, pointer /name.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
    get:
      operationId: listCalibrations
      summary: Stored calibrations, newest first, a page at a time
      security: [{}, {bearer: []}]
      parameters:
        - {name: limit, in: query, description: Items per page., schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: cursor, in: query, description: The next_cursor of the previous page., schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}}
      responses:
        '200':
          description: One page.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CalibrationList'}
        '400': {$ref: '#/components/responses/InvalidParameter'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/calibrations/{name}:
    parameters:
      - {name: name, in: path, required: true, description: A calibration name., schema: {$ref: '#/components/schemas/CalibrationName'}}
    get:
      operationId: getCalibration
      summary: One stored calibration, its transfer functions as tables
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The calibration.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Calibration'}
        '400':
          description: The name is not a calibration name. Code invalid_id.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/aerofoils:
    post:
      operationId: createAerofoil
      summary: Store an aerofoil's section tables under a name (CSV, AeroDyn, or JSON arrays)
      description: |
        The blade section's C_L, C_D (and C_M) against alpha at one or more Reynolds numbers (MODEL.md 11.1),
        stored under `name`, which every operation then takes as `"rotor": {"aerofoil": "NAME"}` (resolved
        before the model runs; the same answer as the table given inline). "csv": one table, columns
        alpha_deg,cl,cd[,cm], '#' comments, at `reynolds`; "aerodyn": an OpenFAST AeroDyn v15 airfoil file, one
        or more tables; "json": `tables`, one per Reynolds number, with arrays alpha_deg, cl, cd and optionally
        cm. Full circle (-180..180 deg) or a symmetric half (0..180 deg, mirrored). The tables are stored as an
        AeroDyn file (GET returns it as `aerodyn`). A stored aerofoil never changes: a name already taken is
        409 name_taken. A bad table (unsorted or repeated angles, NaN, fewer than 2 rows, a gap over 30 deg,
        Re <= 0) is 422 invalid_value naming the line (csv, aerodyn: at /text) or the row (json: at
        /tables/i/alpha_deg/j), and nothing is stored.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/AerofoilRequest'}
            example:
              name: naca0018-re40k
              description: Sheldahl and Klimas 1981, Re 40 000 (every 10-15 deg of their table)
              format: csv
              reynolds: 40000
              text: "alpha_deg,cl,cd\n0,0,0.0214\n10,0.2108,0.062\n20,0.3236,0.282\n30,0.855,0.57\n45,1.05,1.075\n60,0.875,1.47\n75,0.5,1.735\n90,0.09,1.8\n105,-0.32,1.7\n120,-0.67,1.465\n135,-0.93,1.085\n150,-0.77,0.575\n160,-0.635,0.32\n170,-0.85,0.14\n180,0,0.025\n"
      responses:
        '201':
          description: Stored; Location names it.
          headers:
            Location: {description: 'The aerofoil: /v1/aerofoils/NAME.', schema: {type: string}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Aerofoil'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '409':
          description: An aerofoil of that name is stored already. Code name_taken, pointer /name.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '507': {$ref: '#/components/responses/StoreFull'}
    get:
      operationId: listAerofoils
      summary: Stored aerofoils, newest first, a page at a time
      security: [{}, {bearer: []}]
      parameters:
        - {name: limit, in: query, description: Items per page., schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: cursor, in: query, description: The next_cursor of the previous page., schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}}
      responses:
        '200':
          description: One page (without the tables' text).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/AerofoilList'}
        '400': {$ref: '#/components/responses/InvalidParameter'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/aerofoils/{name}:
    parameters:
      - {name: name, in: path, required: true, description: An aerofoil name., schema: {$ref: '#/components/schemas/CalibrationName'}}
    get:
      operationId: getAerofoil
      summary: One stored aerofoil, its summary and its tables as an AeroDyn file
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: The aerofoil.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Aerofoil'}
        '400':
          description: The name is not an aerofoil name. Code invalid_id.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/aerofoils/{name}/polar.svg:
    parameters:
      - {name: name, in: path, required: true, description: An aerofoil name., schema: {$ref: '#/components/schemas/CalibrationName'}}
    get:
      operationId: getAerofoilPolar
      summary: C_L, C_D and C_M against alpha (deg), one curve per Reynolds number, SVG (inline)
      security: [{}, {bearer: []}]
      responses:
        '200':
          description: Three panels (C_L, C_D, C_M about the quarter chord) against the angle of attack, -180..180 deg.
          headers:
            Content-Disposition: {schema: {type: string}, description: inline; filename="aerofoil-NAME-polar.svg"}
          content:
            image/svg+xml:
              schema: {type: string}
        '400':
          description: The name is not an aerofoil name. Code invalid_id.
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/aerofoil-responses:
    post:
      operationId: aerofoilResponse
      summary: The aerofoil on its own, driven by a time series (quasi-steady table or dynamic stall)
      description: |
        The same document as `cyclo aerofoil-response`, as OpenFAST's UnsteadyAero driver runs a section: the
        chosen aerodynamics ("dynamic_stall", the default, or "quasi_steady_table", the table read at alpha_34
        and Re) driven by `time_series` (arrays or CSV text; alpha_deg is the three-quarter-chord angle,
        alpha_ac_deg the quarter-chord angle, default alpha_34 - omega c / (2 V); reynolds per sample, default
        V c / kinematic_viscosity_m2_s) or by `sinusoidal` (pitching about mid-chord in a stream: OpenFAST's
        driver SimMod 1). Returns C_L, C_D, C_M and, with dynamic stall, the states x1..x5, alpha_E, f and
        the cutout weight per sample. The dynamic-stall state starts steady at the first sample. At most
        1 000 000 samples.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/AerofoilResponseRequest'}
            example: {sinusoidal: {mean_deg: 10, amplitude_deg: 10, reduced_frequency: 0.1, cycles: 6}}
      responses:
        '200':
          description: One value per sample in each series.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/AerofoilResponse'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Overloaded'}
# --- paths added by later operations go above this line ---
components:
  responses:
    BadRequest:
      description: Malformed JSON (invalid_json), nesting past 64 (too_deep), or a malformed HTTP message (bad_request).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unprocessable:
      description: Valid JSON, but an invalid or infeasible request.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unauthorized:
      description: A token is required (--tokens-file is set) and none, or an unknown one, was given. Code unauthorized.
      headers:
        WWW-Authenticate: {description: 'Bearer realm="cyclo" (with error="invalid_token" for an unknown token).', schema: {type: string}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Forbidden:
      description: The token has the read scope; the operation needs write. Code forbidden.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotFound:
      description: No such resource. Code not_found.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    InvalidId:
      description: The id in the path is not a ULID. Code invalid_id.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    InvalidParameter:
      description: A query parameter is unknown or malformed. Code invalid_parameter.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    PayloadTooLarge:
      description: The body exceeds --max-body-bytes (default 16 MiB). Code payload_too_large.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Overloaded:
      description: |
        Every compute slot is busy and the wait queue is full, or every connection worker is held (then only
        /healthz and /livez are answered): code overloaded. The store (PostgreSQL) cannot be reached now:
        store_unavailable. The client's address has --max-connections-per-address
        connections open: too_many_connections. The service is stopping: shutting_down. Retry after the
        Retry-After seconds.
      headers:
        Retry-After: {description: Seconds., schema: {type: integer}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    TooManyJobs:
      description: The job queue is full (--max-queue). Code too_many_jobs; retry after the Retry-After seconds.
      headers:
        Retry-After: {description: Seconds., schema: {type: integer}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    JobFinished:
      description: The job has already ended. Code job_finished.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    JobCancelling:
      description: Cancellation requested; the job as it stands (a queued job is already cancelled).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Job'}
    JobAccepted:
      description: |
        Sent with `Prefer: respond-async`: the request was validated and queued as a job (kind optimisation or
        sensitivity); its `result`, once it has succeeded, is the document the synchronous request answers.
      headers:
        Location: {description: 'The job: /v1/jobs/ID.', schema: {type: string}}
        Preference-Applied: {description: respond-async., schema: {type: string}}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Job'}
    RequestTimeout:
      description: |
        The request's line and headers did not arrive within --header-timeout-s (10 s) of its first byte, or
        the whole request within --read-timeout-s (60 s). Code request_timeout; the connection is closed.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    UnsupportedMediaType:
      description: 'A body that is not Content-Type application/json (charset UTF-8 if one is named). Code unsupported_media_type.'
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    StoreFull:
      description: |
        The store would pass --store-quota-bytes (default 2 GiB of database pages in use), or the disk is full;
        nothing was stored. Code store_full. DELETE /v1/cams/{id} frees room.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
  parameters:
    PreferAsync:
      name: Prefer
      in: header
      required: false
      description: '`respond-async` (RFC 7240) runs the request as a job: 202 with the job instead of 200 with the result.'
      schema: {type: string, example: respond-async}
    JobId:
      name: id
      in: path
      required: true
      description: A job id (ULID).
      schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
    CamId:
      name: id
      in: path
      required: true
      description: A cam id (ULID).
      schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
    CampaignId:
      name: id
      in: path
      required: true
      description: A campaign id (ULID).
      schema: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: |
        Only when the service runs with --tokens-file: write operations (POST, DELETE) need a token of scope
        write; reads need one of scope read or write unless --open-reads. /, /healthz and /openapi.yaml are
        always open.
  schemas:
    Error:
      type: object
      description: |
        One request error. `code` is one of a fixed set:
        invalid_json (not parseable), wrong_type, unknown_field, missing_field, out_of_range,
        invalid_value (e.g. an unknown enumeration value), conflicting_fields (members that exclude each
        other), infeasible (valid, but the mechanism or physics cannot do it), too_deep (arrays and objects
        nested deeper than 64: 400), output_too_large (the answer would pass an output limit, e.g. a cam's
        --max-cam-triangles).
      required: [code, pointer, message, expected, got]
      additionalProperties: false
      properties:
        code:
          type: string
          enum: [invalid_json, wrong_type, unknown_field, missing_field, out_of_range, invalid_value,
                 conflicting_fields, infeasible, too_deep, output_too_large]
        pointer: {type: string, description: 'JSON pointer (RFC 6901) of the offending field; empty for the document.'}
        message: {type: string}
        expected: {type: string}
        got: {type: string, description: 'The value given, as compact JSON, or "absent".'}
    Problem:
      type: object
      description: |
        RFC 9457 problem document (application/problem+json); every error the service returns is one.
        `code` is an Error code (400 invalid_json and too_deep, 422 for the others; `pointer` and `errors` name
        the field) or one of the service's: invalid_id, invalid_parameter and bad_request (malformed HTTP)
        (400), unauthorized (401, with WWW-Authenticate), forbidden (403), not_found (404),
        method_not_allowed (405, with Allow), request_timeout (408), job_finished, name_taken and cam_in_use
        (409), payload_too_large (413), uri_too_long (414), unsupported_media_type (415), too_much_work
        (422: the work passes a synchronous request's budget; the detail says what to do), too_many_jobs
        (429, Retry-After), overloaded, too_many_connections and shutting_down (503, Retry-After),
        store_full (507), internal (500: the detail names only the request id, the log has the rest).
        A cam failing its checks (422 infeasible, pointer /cam) carries `report`; too_deep carries `limit`.
      required: [type, title, status, detail]
      properties:
        type: {type: string}
        title: {type: string}
        status: {type: integer}
        detail: {type: string}
        code: {type: string}
        pointer: {type: string}
        errors:
          type: array
          items: {$ref: '#/components/schemas/Error'}
        report: {$ref: '#/components/schemas/CamCheckReport'}
        limit: {type: integer, description: 'too_deep: the deepest nesting a request may have (64).'}
    HarmonicInput:
      description: |
        One higher-harmonic pitch input theta_n(psi) = sine sin(n psi) + cosine cos(n psi)
        = amplitude sin(n (psi + phase)), given either as amplitude/phase or as sine/cosine components.
      oneOf:
        - type: object
          title: amplitude and phase
          required: [harmonic, amplitude_deg]
          additionalProperties: false
          properties:
            harmonic: {type: integer, minimum: 1, maximum: 64}
            amplitude_deg: {type: number, minimum: 0, maximum: 30}
            phase_deg: {type: number, default: 0, minimum: -3600, maximum: 3600}
        - type: object
          title: sine and cosine components
          required: [harmonic]
          additionalProperties: false
          properties:
            harmonic: {type: integer, minimum: 1, maximum: 64}
            sine_deg: {type: number, default: 0, minimum: -30, maximum: 30}
            cosine_deg: {type: number, default: 0, minimum: -30, maximum: 30}
    HarmonicInputResolved:
      type: object
      description: A harmonic input in both forms; phase_deg in [0, 360/n).
      required: [harmonic, sine_deg, cosine_deg, amplitude_deg, phase_deg]
      additionalProperties: false
      properties:
        harmonic: {type: integer, minimum: 1}
        sine_deg: {type: number}
        cosine_deg: {type: number}
        amplitude_deg: {type: number, minimum: 0}
        phase_deg: {type: number}
    OperatingPoint:
      type: object
      additionalProperties: false
      properties:
        rpm: {type: number, exclusiveMinimum: 0, maximum: 20000, default: 600}
        pitch:
          type: object
          additionalProperties: false
          description: Give amplitude_deg (the positive peak of the eccentric schedule) or eccentricity_mm, not both.
          properties:
            amplitude_deg: {type: number, minimum: 0, maximum: 90, default: 40,
                            description: 'Nominal amplitude: the positive peak of the baseline schedule. The default linkage reaches up to about 56.9 deg.'}
            eccentricity_mm: {type: number, minimum: 0, description: 'Eccentric offset; below the toggle limit t + R - L (18.02 mm for the default rotor).'}
            phase_deg: {type: number, minimum: -360, maximum: 360, default: 0,
                        description: 'Eccentric rotation (thrust vectoring): theta(psi) -> theta(psi - phase).'}
    Rotor:
      type: object
      additionalProperties: false
      properties:
        radius_m: {type: number, minimum: 0.005, maximum: 5, default: 0.1}
        span_m: {type: number, minimum: 0.005, maximum: 20, default: 0.23}
        chord_m: {type: number, minimum: 0.001, maximum: 2, default: 0.05}
        blade_count: {type: integer, minimum: 1, maximum: 12, default: 4}
        pitch_axis_chord_fraction: {type: number, minimum: 0, maximum: 1, default: 0.25}
        pitch_pin_chord_fraction: {type: number, minimum: 0, maximum: 1.5, default: 0.65}
        lift_slope_2d_per_rad: {type: number, exclusiveMinimum: 0, maximum: 10, default: 5.2}
        drag:
          type: object
          additionalProperties: false
          description: Profile drag C_D = d0 + d1 |alpha| + d2 alpha^2 (alpha in rad).
          properties:
            d0: {type: number, minimum: 0, maximum: 1, default: 0.031}
            d1: {type: number, minimum: 0, maximum: 10, default: 0}
            d2: {type: number, minimum: 0, maximum: 100, default: 2.4}
        end_plate_diameter_m: {type: number, minimum: 0, maximum: 20, default: 0.27}
        end_plate_thickness_m: {type: number, minimum: 0, maximum: 1, default: 0.003}
        blade_mass_kg: {type: number, minimum: 0, maximum: 100, default: 0.0207,
                        description: 'Blade mass with end fittings, pins and pin bearing (MODEL 11.3). Default: an estimate for the Bath blade (README), not a measurement; weigh your own.'}
        cg_behind_pitch_axis_m: {type: number, minimum: -2, maximum: 2, default: 0.0107,
                                 description: 'Chordwise distance of the centre of gravity behind the pitch axis (towards the trailing edge); negative for a centre of gravity ahead of the axis (a mass-balanced blade). Default: the estimate.'}
        pitch_inertia_kg_m2: {type: number, minimum: 0, maximum: 100, default: 6.0e-6,
                              description: 'Moment of inertia about the pitch axis; at least blade_mass_kg x cg_behind_pitch_axis_m^2 (parallel-axis theorem). Default: the estimate.'}
        aerofoil:
          description: 'An inline table, or the name of a stored aerofoil (POST /v1/aerofoils; the service only, where it is resolved before the model runs).'
          oneOf:
            - {$ref: '#/components/schemas/InlineAerofoil'}
            - {$ref: '#/components/schemas/CalibrationName'}
        aerofoil_reynolds: {type: number, minimum: 1, maximum: 1.0e9,
                            description: 'Read the aerofoil tables at this chord Reynolds number instead of each sample''s rho V c / mu.'}
    InlineAerofoil:
      type: object
      additionalProperties: false
      required: [text]
      description: |
        The blade section's tables for model.aerodynamics "quasi_steady_table" and "dynamic_stall" (MODEL.md 11.1);
        absent: the default NACA 0018 tables (Sheldahl and Klimas 1981, Re 10,000 to 160,000). "csv": one table,
        columns alpha_deg,cl,cd[,cm], '#' comments, at the given Reynolds number; "aerodyn": an OpenFAST AeroDyn v15
        airfoil file, one or more tables. Full circle (-180..180 deg) or a symmetric half (0..180 deg, mirrored).
        A bad table is a 400 invalid_value at /rotor/aerofoil/text whose message names the line.
      properties:
        format: {type: string, enum: [csv, aerodyn], default: csv}
        name: {type: string, default: aerofoil}
        reynolds: {type: number, minimum: 1, maximum: 1.0e9, description: 'csv only (required there): the table''s chord Reynolds number.'}
        text: {type: string}
    DynamicStallOptions:
      type: object
      additionalProperties: false
      description: |
        model.aerodynamics "dynamic_stall" only (MODEL.md 11.2): OpenFAST UnsteadyAero's UAMod 4 (hgm), 5 (hgm_vortex)
        or 6 (oye); f_st "monotone" (the theory page's construction) or "openfast" (as v4.0.5 builds it). Time
        constants in semichords, OpenFAST's defaults.
      properties:
        formulation: {type: string, enum: [hgm, hgm_vortex, oye], default: hgm}
        f_st: {type: string, enum: [monotone, openfast], default: monotone}
        T_f0: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 3}
        T_p: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 1.7}
        T_V0: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 6}
        T_VL: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 11}
        max_revolutions: {type: integer, minimum: 2, maximum: 1000, default: 200}
    DynamicStallParameters:
      type: object
      additionalProperties: false
      required: [formulation, f_st, separation_on, T_f0, T_p, T_V0, T_VL, tables]
      description: |
        dynamic_stall only: the parameters the model derived from each table of the aerofoil (as OpenFAST v4.0.5's
        AirfoilInfo derives them: C_d0 the least C_D within 20 deg; the attached range [alpha_lower, alpha_upper]
        where the smoothed C_n slope stays within 90 % of its largest; least-squares lines through the table
        points in the middle 60 % of that range: the C_L line's slope is lift_slope_per_rad (C_L,alpha), the C_n
        line's zero alpha_0) and the time constants used. Between two tables the model interpolates them in log Re.
        separation: the static separation function f_st and the fully separated coefficient at the table's
        angles (C_L,fs for hgm and oye, C_n,fs for hgm_vortex: separation_on).
      properties:
        formulation: {type: string, enum: [hgm, hgm_vortex, oye]}
        f_st: {type: string, enum: [monotone, openfast]}
        separation_on: {type: string, enum: [cl, cn]}
        T_f0: {type: number}
        T_p: {type: number}
        T_V0: {type: number}
        T_VL: {type: number}
        tables:
          type: array
          description: One per table of the aerofoil, by increasing Reynolds number; a table without an attached range or with a lift slope that is not positive is not used (usable false, reason).
          items:
            type: object
            additionalProperties: false
            required: [reynolds, usable]
            properties:
              reynolds: {type: number}
              usable: {type: boolean}
              reason: {type: string}
              alpha_0_deg: {type: number}
              lift_slope_per_rad: {type: number, description: 'C_L,alpha'}
              normal_force_slope_per_rad: {type: number, description: 'C_n,alpha'}
              cd0: {type: number}
              cm0: {type: number}
              alpha_1_deg: {type: number, description: 'Where f_st = 0.7 above alpha_0.'}
              alpha_2_deg: {type: number, description: 'Where f_st = 0.7 below alpha_0.'}
              cn1: {type: number, description: 'Static C_n at alpha_1 (the vortex threshold of hgm_vortex).'}
              cn2: {type: number}
              alpha_upper_deg: {type: number}
              alpha_lower_deg: {type: number}
              f_st_zero_upper_deg: {type: number, description: 'monotone: f_st = 0 from this angle up.'}
              f_st_zero_lower_deg: {type: number, description: 'monotone: f_st = 0 from this angle down.'}
              separation:
                type: object
                additionalProperties: false
                required: [alpha_deg, f_st, c_fs]
                properties:
                  alpha_deg: {type: array, items: {type: number}}
                  f_st: {type: array, items: {type: number, minimum: 0, maximum: 1}}
                  c_fs: {type: array, items: {type: number}}
    StallSummary:
      type: object
      additionalProperties: false
      description: Where blade 1 separates (f below 0.7) over the revolution, table models only.
      properties:
        separated_below_f: {type: number}
        separated_fraction: {type: number, minimum: 0, maximum: 1}
        azimuth_ranges_deg:
          type: array
          description: '[first, last] separated azimuth of each run, blade 1''s own azimuth; a run through 0 has first > last.'
          items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        min_f: {type: number}
        peak_alpha_deg: {type: number, description: 'Peak |alpha| of the quasi-steady three-quarter-chord angle.'}
        peak_alpha_azimuth_deg: {type: number}
        peak_table_alpha_deg: {type: number, description: 'Peak |angle the table is read at| (lagged, lifting-line, camber removed).'}
    Air:
      type: object
      additionalProperties: false
      properties:
        pressure_pa: {type: number, minimum: 1000, maximum: 2000000, default: 101325}
        temperature_k: {type: number, minimum: 150, maximum: 500, default: 288.15}
        gas_constant_j_per_kg_k: {type: number, minimum: 50, maximum: 5000, default: 287.05}
        gamma: {type: number, exclusiveMinimum: 1, maximum: 2, default: 1.4}
        viscosity_pa_s: {type: number, minimum: 1.0e-7, maximum: 0.01, default: 1.81e-5}
    ModelOptions:
      type: object
      additionalProperties: false
      properties:
        steps_per_revolution: {type: integer, minimum: 36, maximum: 3600, default: 360,
                               description: 'Must exceed twice the highest harmonic analysed.'}
        inflow_factor: {type: number, minimum: 0, maximum: 5, default: 1, description: 'kappa in V_i = kappa sqrt(T / (2 rho A_R)).'}
        inflow_relaxation: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5}
        inflow_tolerance: {type: number, minimum: 1.0e-12, maximum: 0.01, default: 1.0e-4,
                           description: 'Relative on V_i, absolute (rad) on direction.'}
        max_inflow_iterations: {type: integer, minimum: 1, maximum: 10000, default: 200}
        aerodynamics: {type: string, enum: [indicial, quasi_steady, attached, quasi_steady_table, dynamic_stall, vortex], default: indicial,
                       description: '"indicial" (= "attached") and "quasi_steady": the attached-flow model (MODEL.md 4.2) with or without the Wagner lag. "quasi_steady_table": the aerofoil table at the indicial angle; "dynamic_stall": OpenFAST UnsteadyAero on the table, marched to periodicity. "vortex": the whole rotor in one 2D discrete-vortex field (unsteady thin aerofoils, free wake, leading-edge shedding; README "The vortex model"), about 10 s of CPU an evaluation at its defaults: its wake carries the induced flow, so `inflow` is "none" (taken when absent; another inflow is a conflicting_fields error), HHC matrices are by finite differences, and work past the synchronous deadline is refused up front (422 too_much_work) in favour of a job (`Prefer: respond-async`).'}
        table_angle: {type: string, enum: [virtual_camber, three_quarter_chord], default: virtual_camber,
                      description: 'Table models: read the table without the flow-curvature part of alpha (which then shifts the attached lift) or at the plain three-quarter-chord angle (MODEL.md 11.1).'}
        dynamic_stall: {$ref: '#/components/schemas/DynamicStallOptions'}
        vortex: {$ref: '#/components/schemas/VortexOptions'}
        apparent_mass: {type: boolean, default: true}
        end_plates: {type: boolean, default: false, description: 'Add end-plate friction power (thesis 5.64-5.70).'}
        vibration_harmonics: {type: integer, minimum: 1, maximum: 8, default: 4, description: 'K: z holds k Nb/Rev, k = 1..K.'}
        harmonics: {type: integer, minimum: 1, maximum: 64, default: 16, description: 'Harmonics reported, n = 1..this.'}
        time_history: {type: boolean, default: false, description: 'Include the periodic revolution, hub and blade 1.'}
        hub_loads: {type: string, enum: [aerodynamic, total], default: aerodynamic,
                    description: 'Hub series the harmonics and the vibration vector use (MODEL 11.3): the aerodynamic load alone (the thesis), or aerodynamic plus the blades'' inertial load (what a force balance measures).'}
        inflow: {type: string, enum: [uniform, dmst, none],
                 description: 'Inflow model: uniform momentum in one stream tube (MODEL 5), double multiple stream tube (MODEL 11.5, README), or "none" (still air at the blades, no unknowns; any aerodynamics model). Default "uniform"; "none" with aerodynamics "vortex", which requires it.'}
        dmst_tubes: {type: integer, minimum: 1, maximum: 180, default: 18,
                     description: 'dmst: stream tubes along the mean thrust, each crossing the orbit twice (upstream and downstream).'}
    VortexOptions:
      type: object
      additionalProperties: false
      description: |
        Settings of the "vortex" aerodynamics model (only with it: elsewhere a conflicting_fields error). The
        march's cost grows about as (steps_per_revolution x max_revolutions)^2 (the vortices it sheds): 12
        revolutions of 180 steps take about 11.6 s of CPU at 40 deg. model.steps_per_revolution (default 360)
        must be a multiple of steps_per_revolution: the march's forces are carried to the model's grid by
        trigonometric interpolation.
      properties:
        steps_per_revolution: {type: integer, minimum: 36, maximum: 1440, default: 180, description: Time steps of the march per revolution.}
        min_revolutions: {type: integer, minimum: 2, maximum: 50, default: 6}
        max_revolutions: {type: integer, minimum: 2, maximum: 100, default: 12, description: 'At least min_revolutions.'}
        average_revolutions: {type: integer, minimum: 1, maximum: 50, default: 4,
                              description: 'The reported revolution is the phase average of the last these marched.'}
        periodicity_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.002,
                                description: 'C_T units, periodicity "change": converged when the mean and harmonics of C_Tx, C_Ty change by less from one revolution to the next (after min_revolutions).'}
        periodicity: {type: string, enum: [change, standard_error], default: change,
                      description: 'When the march stops: "change" (the revolution-to-revolution change below periodicity_tolerance, the last average_revolutions reported), or "standard_error" (every revolution after transient_revolutions in the phase average, stopped when its standard error, corrected for the revolutions'' lag-1 correlation, is below standard_error_tolerance; at 40 deg the flow is chaotic and that takes hundreds of revolutions: README).'}
        standard_error_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.01,
                                   description: 'C_T units, periodicity "standard_error".'}
        transient_revolutions: {type: integer, minimum: 0, maximum: 50, default: 4,
                                description: 'periodicity "standard_error": revolutions left out of the phase average; max_revolutions must be at least this + 3.'}
        lesp_critical: {type: number, exclusiveMinimum: 0, maximum: 2, default: 0.18,
                        description: 'Critical leading-edge suction parameter: a leading-edge vortex is shed above it (NACA 0018 at Re ~ 3e4; README).'}
        leading_edge_shedding: {type: boolean, default: true}
        finite_span: {type: boolean, default: true, description: 'The elliptic lifting-line correction with AR = span / chord.'}
        flow_frames: {type: integer, minimum: 0, maximum: 72, default: 0,
                      description: 'Pictures of the flow over the last revolution marched, evenly spaced in azimuth (the response''s `flow`; a job links each frame as SVG).'}
      example: {steps_per_revolution: 60, min_revolutions: 6, max_revolutions: 6, average_revolutions: 2, flow_frames: 4}
    PerformanceRequest:
      type: object
      additionalProperties: false
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc:
          type: array
          maxItems: 16
          items: {$ref: '#/components/schemas/HarmonicInput'}
          description: Higher-harmonic pitch inputs superposed on the eccentric schedule; each harmonic at most once.
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
    Pitch:
      type: object
      required: [eccentricity_mm, amplitude_deg, phase_deg, peak_deg, peak_azimuth_deg, trough_deg, trough_azimuth_deg, hhc]
      additionalProperties: false
      properties:
        eccentricity_mm: {type: number}
        amplitude_deg: {type: number, description: Nominal amplitude (positive peak of the eccentric schedule alone).}
        phase_deg: {type: number, description: Eccentric rotation.}
        peak_deg: {type: number, description: Positive peak of the total schedule (with HHC).}
        peak_azimuth_deg: {type: number}
        trough_deg: {type: number}
        trough_azimuth_deg: {type: number}
        hhc:
          type: array
          items: {$ref: '#/components/schemas/HarmonicInputResolved'}
    Mean:
      type: object
      required: [ct, ctx, cty, cp, cq, thrust_n, fx_n, fy_n, thrust_direction_deg, power_w, aero_power_w,
                 end_plate_power_w, torque_n_m, power_loading_n_per_w, disc_loading_n_per_m2]
      additionalProperties: false
      properties:
        ct: {type: number, description: '|mean F| / (rho A_R (omega R)^2)'}
        ctx: {type: number}
        cty: {type: number}
        cp: {type: number, description: 'P / (rho A_R (omega R)^3)'}
        cq: {type: number, description: 'Shaft torque / (rho A_R (omega R)^2 R); equals cp without end plates.'}
        thrust_n: {type: number}
        fx_n: {type: number}
        fy_n: {type: number}
        thrust_direction_deg: {type: number, description: 'Direction of the mean hub force from +X towards +Y.'}
        power_w: {type: number}
        aero_power_w: {type: number}
        end_plate_power_w: {type: number}
        torque_n_m: {type: number}
        power_loading_n_per_w: {type: number}
        disc_loading_n_per_m2: {type: number}
    Harmonic:
      type: object
      required: [n, sine, cosine, amplitude, phase_deg]
      additionalProperties: false
      properties:
        n: {type: integer, minimum: 1}
        sine: {type: number}
        cosine: {type: number}
        amplitude: {type: number, minimum: 0}
        phase_deg: {type: number, description: 'atan2(sine, cosine), in (-180, 180].'}
    Vibration:
      type: object
      required: [labels, z, j, v]
      additionalProperties: false
      properties:
        labels:
          type: array
          items: {type: string, pattern: '^ct[xy]_[sc]_[0-9]+$'}
          description: 'ctx_s_4, ctx_c_4, cty_s_4, cty_c_4, ctx_s_8, ... (s sine, c cosine component, then the harmonic).'
        z:
          type: array
          items: {type: number}
        j: {type: number, minimum: 0, description: 'J = z^T z'}
        v: {type: number, minimum: 0, description: 'V = sqrt(J)'}
    HubLoadSeries:
      type: object
      required: [mean_ctx, mean_cty, mean_cq, ctx, cty, cq]
      additionalProperties: false
      properties:
        mean_ctx: {type: number}
        mean_cty: {type: number}
        mean_cq: {type: number}
        ctx: {type: array, items: {$ref: '#/components/schemas/Harmonic'}}
        cty: {type: array, items: {$ref: '#/components/schemas/Harmonic'}}
        cq: {type: array, items: {$ref: '#/components/schemas/Harmonic'}}
    HubLoads:
      type: object
      description: 'Hub-load harmonics in C_T units by contribution (MODEL 11.3): the aerodynamic load, the blades'' inertial load -m a_G, and their sum.'
      required: [vibration_from, aerodynamic, inertial, total]
      additionalProperties: false
      properties:
        vibration_from: {type: string, enum: [aerodynamic, total], description: 'The series `harmonics` and `vibration` report (model.hub_loads).'}
        aerodynamic: {$ref: '#/components/schemas/HubLoadSeries'}
        inertial: {$ref: '#/components/schemas/HubLoadSeries'}
        total: {$ref: '#/components/schemas/HubLoadSeries'}
    PerformanceResponse:
      type: object
      required: [operating_point, pitch, mean, inflow, harmonics, hub_loads, vibration, convergence]
      additionalProperties: false
      properties:
        operating_point:
          type: object
          required: [rpm, omega_rad_s, tip_speed_m_s, density_kg_m3, steps_per_revolution]
          additionalProperties: false
          properties:
            rpm: {type: number}
            omega_rad_s: {type: number}
            tip_speed_m_s: {type: number}
            density_kg_m3: {type: number}
            steps_per_revolution: {type: integer}
        pitch: {$ref: '#/components/schemas/Pitch'}
        mean: {$ref: '#/components/schemas/Mean'}
        inflow:
          type: object
          required: [velocity_m_s, direction_deg]
          additionalProperties: false
          properties:
            velocity_m_s: {type: number, minimum: 0, description: 'Uniform: V_i. dmst: the orbit mean of the inflow speed at the blades.'}
            direction_deg: {type: number, description: 'Direction the induced flow moves (opposite the mean thrust).'}
            model: {type: string, enum: [uniform, dmst, none]}
            dmst_tubes: {type: integer, description: 'dmst only.'}
        harmonics:
          type: object
          required: [ctx, cty, cq]
          additionalProperties: false
          properties:
            ctx: {type: array, items: {$ref: '#/components/schemas/Harmonic'}}
            cty: {type: array, items: {$ref: '#/components/schemas/Harmonic'}}
            cq: {type: array, items: {$ref: '#/components/schemas/Harmonic'}}
        hub_loads: {$ref: '#/components/schemas/HubLoads'}
        vibration: {$ref: '#/components/schemas/Vibration'}
        convergence:
          type: object
          required: [converged, inflow_iterations, inflow_residual_velocity, inflow_residual_direction_rad, inflow_tolerance, periodic_solution]
          additionalProperties: false
          properties:
            converged: {type: boolean}
            inflow_iterations: {type: integer}
            inflow_residual_velocity: {type: number}
            inflow_residual_direction_rad: {type: number}
            inflow_tolerance: {type: number}
            periodic_solution: {type: string, enum: [closed_form, march]}
            periodic_converged: {type: boolean, description: 'march only'}
            periodic_revolutions: {type: integer, description: 'march only: revolutions marched'}
            periodic_residual: {type: number, description: 'march only: the last revolution''s largest change of C_L, C_D or C_M (vortex: of the mean and harmonics of C_Tx, C_Ty, C_T units)'}
            periodic_tolerance: {type: number}
            periodic_residual_units: {type: string, enum: [ct], description: 'vortex only.'}
            averaged_revolutions: {type: integer, description: 'vortex only: revolutions in the reported phase average.'}
            periodic_criterion: {type: string, enum: [change, standard_error], description: 'vortex only: model.vortex.periodicity.'}
        aerodynamics:
          type: object
          additionalProperties: false
          description: Table models and the vortex model.
          properties:
            model: {type: string}
            reynolds_clamped_samples: {type: integer, description: 'Samples whose Re lay outside the tables'' range (nearest table used).'}
            dynamic_stall_parameters: {$ref: '#/components/schemas/DynamicStallParameters'}
            vortex:
              type: object
              description: 'vortex only: the settings used (model.vortex with its defaults).'
            revolutions: {type: integer, description: 'vortex only: revolutions marched.'}
            last_change: {type: number, description: 'vortex only: the last revolution-to-revolution change (C_T units; convergence.periodic_residual with periodicity "change").'}
            averaged_revolutions: {type: integer, description: 'vortex only: revolutions in the reported phase average.'}
            standard_error: {type: number, minimum: 0, description: 'vortex only: standard error of the reported phase average, the largest over the mean and harmonics of C_Tx, C_Ty (C_T units; lag-1 corrected; 0 with fewer than 2 averaged revolutions). Whichever criterion stopped the march: the uncertainty the chaotic flow leaves in the figures.'}
            standard_error_ct: {type: number, minimum: 0, description: 'vortex only: the same for the mean C_T.'}
            standard_error_blade_passage: {type: number, minimum: 0, description: 'vortex only: the same for the blade-passage (Nb/Rev) harmonic of C_Tx, C_Ty.'}
            free_vortices: {type: integer, minimum: 0, description: 'vortex only: free vortices in the field at the end of the march.'}
            lev_fraction: {type: number, minimum: 0, maximum: 1,
                           description: 'vortex only: the fraction of blade 1''s march steps (last revolution) that shed a leading-edge vortex.'}
        flow: {$ref: '#/components/schemas/FlowPictures'}
        stall: {$ref: '#/components/schemas/StallSummary'}
        time_history:
          type: object
          required: [azimuth_deg, hub, blade]
          properties:
            azimuth_deg: {type: array, items: {type: number}}
            hub:
              type: object
              properties:
                fx_n: {type: array, items: {type: number}}
                fy_n: {type: array, items: {type: number}}
                torque_n_m: {type: array, items: {type: number}}
                ctx: {type: array, items: {type: number}}
                cty: {type: array, items: {type: number}}
                cq: {type: array, items: {type: number}}
            blade:
              type: object
              description: Blade 1; the other blades run the same function of their own azimuth.
              properties:
                theta_deg: {type: array, items: {type: number}}
                pitch_rate_rad_s: {type: array, items: {type: number}}
                alpha_deg: {type: array, items: {type: number}}
                alpha_effective_deg: {type: array, items: {type: number}}
                cl: {type: array, items: {type: number}}
                cd: {type: array, items: {type: number}}
                speed_m_s: {type: array, items: {type: number}}
                fx_n: {type: array, items: {type: number}}
                fy_n: {type: array, items: {type: number}}
                cm: {type: array, items: {type: number}, description: 'Table models: about the pitch axis, nose-up positive.'}
                alpha_table_deg: {type: array, items: {type: number}, description: 'Table models: the angle the table is read at.'}
                f: {type: array, items: {type: number}, description: 'Table models: separation point (dynamic state, or f_st).'}
                cl_circulatory: {type: array, items: {type: number}}
                cl_separated: {type: array, items: {type: number}}
                cl_vortex: {type: array, items: {type: number}}
                cl_apparent_mass: {type: array, items: {type: number}, description: 'dynamic_stall only.'}
                reynolds: {type: array, items: {type: number}}
                lesp: {type: array, items: {type: number}, description: 'vortex only: the leading-edge suction parameter A0.'}
                lev: {type: array, items: {type: number, enum: [0, 1]}, description: 'vortex only: 1 where a leading-edge vortex was shed.'}
            inflow:
              type: object
              description: The inflow along the orbit, the air velocity at blade 1 (constant for uniform inflow).
              properties:
                x_m_s: {type: array, items: {type: number}}
                y_m_s: {type: array, items: {type: number}}
    FlowPictures:
      type: object
      description: |
        The vortex model's flow over the last revolution marched (model.vortex.flow_frames > 0), seen from +Z
        with X right and Y up: discs of area proportional to |circulation| (red counter-clockwise, blue
        clockwise, a dark outline where shed at a leading edge), blades as lines with a dot at the leading
        edge, the blade circle dashed; one circulation scale for every frame. A synchronous response holds
        the SVG text (`svg`); a job's result (GET /v1/jobs/{id}) links each frame instead (`links`,
        GET /v1/jobs/{id}/flow/{k}.svg).
      required: [frames, azimuth_deg, time_s, vortices]
      additionalProperties: false
      properties:
        frames: {type: integer, minimum: 1}
        azimuth_deg: {type: array, items: {type: number}, description: Blade 1's azimuth in each frame.}
        time_s: {type: array, items: {type: number}, description: Time since the start of the march.}
        vortices: {type: array, items: {type: integer}, description: Free vortices in each frame.}
        svg: {type: array, items: {type: string}, description: 'Each frame as an SVG document (synchronous responses).'}
        links: {type: array, items: {type: string}, description: 'Each frame, /v1/jobs/{id}/flow/{k}.svg (job results).'}
        files: {type: array, items: {type: string}, description: 'cyclo performance --flow-svg DIR: the files written.'}
        drawing: {type: string}
    CamOptions:
      type: object
      additionalProperties: false
      description: |
        The face cam (MODEL.md 9); every member optional. Defaults follow SLS PA12 practice with a 623
        miniature bearing (3 x 10 x 4 mm) on each pitch pin. The plate's outer and bore diameters follow from
        the groove plus the minimum wall unless given; the bolt pitch circle defaults to just outside the
        groove (a land of max(min_wall_mm, diameter_mm / 2) each side of the holes).
      properties:
        bearing_od_mm: {type: number, exclusiveMinimum: 0, maximum: 100, default: 10}
        clearance_mm: {type: number, minimum: 0, maximum: 5, default: 0.3, description: Running clearance per side.}
        groove_depth_mm: {type: number, exclusiveMinimum: 0, maximum: 200, default: 5, description: Less than plate_thickness_mm.}
        plate_thickness_mm: {type: number, exclusiveMinimum: 0, maximum: 200, default: 10}
        outer_diameter_mm: {type: number, exclusiveMinimum: 0, maximum: 5000}
        bore_diameter_mm: {type: number, exclusiveMinimum: 0, maximum: 5000, description: Less than outer_diameter_mm.}
        bolts:
          type: object
          additionalProperties: false
          properties:
            count: {type: integer, minimum: 0, maximum: 64, default: 6}
            diameter_mm: {type: number, exclusiveMinimum: 0, maximum: 100, default: 3.4, description: M3 clearance.}
            pitch_circle_mm: {type: number, exclusiveMinimum: 0, maximum: 5000, description: Diameter; holes sit half a pitch off the notch.}
        min_wall_mm: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1.5}
        chord_tolerance_mm: {type: number, minimum: 0.0001, maximum: 1, default: 0.01, description: Largest chord-to-curve distance of every exported polyline.}
        pressure_angle_limit_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, default: 65, description: A warning is given above 45 deg.}
        bearing_width_mm: {type: number, exclusiveMinimum: 0, maximum: 100, default: 4, description: 'Width of the pin bearing''s outer ring in contact with the groove wall (Hertz line contact, MODEL 11.4).'}
        allowable_contact_pressure_mpa: {type: number, exclusiveMinimum: 0, maximum: 10000, default: 40,
                                         description: 'Largest Hertz contact pressure the groove wall may carry. Default for SLS PA12: half the first-yield pressure 1.67 Y at Y = 48 MPa (README).'}
        bearing_load_rating_n: {type: number, exclusiveMinimum: 0, maximum: 10000000, description: 'The pin bearing''s load rating (e.g. its basic static rating C_0); the largest groove force is checked against it when given.'}
        friction_coefficient: {type: number, minimum: 0, maximum: 1, default: 0, description: 'Pin-groove friction coefficient; the mean power it absorbs is reported.'}
        draft: {type: boolean, default: false, description: Cut the cam even when a check fails (the manifest lists the failures).}
    CamRequest:
      description: |
        A performance request plus "cam". When the build includes the optimisation operation, a request may
        instead carry "optimisation" (the OptimisationRequest member): the optimum is computed and its
        inputs are cut. A failing check gives 422 with code infeasible, pointer /cam, and the check report.
      type: object
      additionalProperties: false
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc:
          type: array
          maxItems: 16
          items: {$ref: '#/components/schemas/HarmonicInput'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
        optimisation: {type: object, description: As in the optimisation request.}
        cam: {$ref: '#/components/schemas/CamOptions'}
        label: {$ref: '#/components/schemas/CamLabel'}
        notes: {$ref: '#/components/schemas/CamNotes'}
    CamLabel:
      type: string
      maxLength: 120
      description: |
        A short label for telling cams apart ("3/Rev 2.15 deg at 9.1 deg, rig A"): at most 120 characters (code
        points), no control characters other than newline and tab (else 422 invalid_value). "" is no label.
    CamNotes:
      type: string
      maxLength: 4000
      description: Free text about the cam, at most 4000 characters, no control characters other than newline and tab.
    CamLabelEdit:
      type: object
      additionalProperties: false
      minProperties: 1
      properties:
        label: {oneOf: [{$ref: '#/components/schemas/CamLabel'}, {type: 'null'}]}
        notes: {oneOf: [{$ref: '#/components/schemas/CamNotes'}, {type: 'null'}]}
    CamCheck:
      type: object
      description: |
        One manufacturability check. margin > 0 is the safe side (value - limit for a minimum, limit - value
        for a maximum). severity: ok, info (a figure without a limit), warning (passes), error (fails the cut).
        Names: centreline_closed, centreline_simple, radius_of_curvature (vs the groove half-width: no
        undercut), groove_walls_simple, wall_outer_edge, wall_bore, wall_bolt_holes, wall_notch,
        floor_thickness, pressure_angle (groove normal vs the pin's free direction, normal to the
        pivot-to-pin arm), pin_load_factor (1 / cos of it), peak_pitch, pitch_rate (deg per deg of azimuth),
        pitch_rate_at_rpm (deg/s), solid_valid (closed, 2-manifold, outward, no self-intersection),
        contact_pressure (Hertz pressure of the pin bearing on the groove wall vs the allowable, MPa),
        bearing_load (largest groove force vs bearing_load_rating_n, when given), groove_wall_change (a warning:
        the contact force changes wall, the pin crosses the running clearance), pin_self_locking.
      required: [name, value, limit, margin, unit, passed, severity, where, azimuth_deg, advice]
      properties:
        name: {type: string}
        value: {type: [number, 'null']}
        limit: {type: [number, 'null']}
        margin: {type: [number, 'null']}
        unit: {type: string}
        passed: {type: boolean}
        severity: {type: string, enum: [ok, info, warning, error]}
        where: {type: string}
        azimuth_deg: {type: [number, 'null'], description: 'Rotor azimuth psi of the governing value, when it belongs to the groove.'}
        advice: {type: string, description: What to change; empty when nothing needs changing.}
    CamCheckReport:
      type: object
      description: The report a failed cut carries (in the 422 problem document as "report").
      required: [passed, failed, checks]
      properties:
        passed: {type: boolean}
        failed: {type: array, items: {type: string}}
        checks: {type: array, items: {$ref: '#/components/schemas/CamCheck'}}
    CamManifest:
      type: object
      description: |
        Written as manifest.json beside cam.stl (binary, mm), cam.3mf (the same mesh, 3MF), cam.dxf (R2000,
        $INSUNITS = 4; closed polylines on OUTLINE, BORE, HOLES, NOTCH, GROOVE_INNER, GROOVE_OUTER, CENTRELINE;
        parameters on TEXT),
        preview.svg, departure.svg and loads.svg. Frame: MODEL.md 1's XY seen from +Z, grooved face at
        z = plate_thickness_mm with the rotor on its +Z side, index notch on +X (psi = 0).
      required: [format, units, passed, draft, failed, inputs, pitch, kinematics, checks, geometry, performance, loads, files]
      properties:
        format: {type: string, const: cyclo-cam/1}
        units: {type: object}
        passed: {type: boolean}
        draft: {type: boolean}
        failed: {type: array, items: {type: string}}
        inputs:
          type: object
          properties:
            request: {type: object, description: The request as given.}
            resolved:
              type: object
              properties:
                rotor: {type: object}
                rpm: {type: number}
                cam: {type: object, description: CamOptions with every default filled in.}
        optimisation:
          type: object
          description: Present when the request carried "optimisation"; method, status, message, inputs, reduction.
        pitch: {$ref: '#/components/schemas/Pitch'}
        kinematics:
          type: object
          properties:
            max_pitch_rate_deg_per_deg: {type: number}
            max_pitch_rate_azimuth_deg: {type: number}
            max_pitch_rate_deg_s: {type: number}
            max_pressure_angle_deg: {type: number}
            max_pressure_angle_azimuth_deg: {type: number}
            pin_load_factor: {type: number}
            min_radius_of_curvature_mm: {type: number}
            min_radius_of_curvature_azimuth_deg: {type: number}
        checks: {type: array, items: {$ref: '#/components/schemas/CamCheck'}}
        geometry:
          type: object
          properties:
            outer_diameter_mm: {type: number}
            bore_diameter_mm: {type: number}
            groove_width_mm: {type: number}
            groove_depth_mm: {type: number}
            plate_thickness_mm: {type: number}
            bolts: {type: object, properties: {count: {type: integer}, diameter_mm: {type: number}, pitch_circle_mm: {type: number}}}
            notch: {type: object, properties: {width_mm: {type: number}, depth_mm: {type: number}, azimuth_deg: {type: number}}}
            baseline_circle: {type: object, description: 'The four-bar circle, radius L about the eccentric point E.',
                              properties: {centre_x_mm: {type: number}, centre_y_mm: {type: number}, radius_mm: {type: number}}}
            centreline_length_mm: {type: number}
            centreline_points: {type: integer}
            max_departure_mm: {type: number, description: Largest radial departure of the centreline from the baseline circle.}
            chord_tolerance_mm: {type: number}
            frame: {type: string}
            mesh:
              type: object
              properties:
                triangles: {type: integer}
                vertices: {type: integer}
                two_manifold: {type: boolean}
                closed: {type: boolean}
                outward_oriented: {type: boolean}
                self_intersecting: {type: boolean}
                volume_mm3: {type: number}
                analytic_volume_mm3: {type: number}
                message: {type: string}
        loads:
          type: object
          description: |
            Pitch-pin and groove loads (MODEL 11.4) of blade 1 over the revolution, from the rotor model's periodic
            revolution and the blade mass properties: M_pin (N m, positive increasing pitch), the groove force on the
            pin (N) and the wall carrying it (outer, inner), the pivot bearing force, the Hertz contact pressure
            (MPa), their peaks with azimuths, the azimuths where the force changes wall, and the mean power the
            pitch mechanism absorbs (friction, W, whole rotor).
          required: [blade, options, peak, wall_changes, mean_absorbed_power_w, mean_pitch_power_w, per_azimuth]
          properties:
            blade: {type: object, properties: {blade_mass_kg: {type: number}, cg_behind_pitch_axis_m: {type: number}, pitch_inertia_kg_m2: {type: number}}}
            options: {type: object}
            peak: {type: object}
            wall_changes:
              type: array
              items: {type: object, properties: {azimuth_deg: {type: number}, from: {type: string}, to: {type: string}}}
            mean_absorbed_power_w: {type: number}
            mean_pitch_power_w: {type: number}
            per_azimuth: {type: object}
        performance:
          type: object
          description: The schedule's predicted performance and hub vibration from the rotor model.
          properties:
            mean: {$ref: '#/components/schemas/Mean'}
            vibration: {$ref: '#/components/schemas/Vibration'}
            converged: {type: boolean}
            inflow_iterations: {type: integer}
        files:
          type: object
          properties:
            stl: {type: string}
            dxf: {type: string}
            svg: {type: string}
            departure_svg: {type: string}
            loads_svg: {type: string, description: 'Written by the command-line cut (cyclo cam) beside the other files; the service draws it from the manifest (GET /v1/cams/{id}/loads.svg).'}
            manifest: {type: string}
            3mf: {type: string, description: 'cam.3mf, the same mesh as a 3MF package; absent when there is no mesh (a draft whose outlines cross).'}
    HarmonicList:
      type: array
      minItems: 1
      uniqueItems: true
      items: {type: integer, minimum: 1, maximum: 64, description: 'Also below steps_per_revolution / 2.'}
    PerformanceState:
      type: object
      description: One evaluated schedule as the performance operation reports it.
      required: [pitch, mean, vibration]
      additionalProperties: false
      properties:
        pitch: {$ref: '#/components/schemas/Pitch'}
        mean: {$ref: '#/components/schemas/Mean'}
        vibration: {$ref: '#/components/schemas/Vibration'}
    HhcStatistics:
      type: object
      required: [model_evaluations, derivative_evaluations, revolutions, wall_time_s]
      additionalProperties: false
      properties:
        model_evaluations: {type: integer, description: 'Converged model solves (inflow fixed point solved).'}
        derivative_evaluations: {type: integer, description: 'Forward-mode passes giving exact derivatives.'}
        revolutions: {type: integer, description: 'Blade-element revolutions computed in all.'}
        wall_time_s: {type: number}
        iterations: {type: integer, description: 'Optimisation only: Ipopt iterations; NLopt objective evaluations; 1 for a single step.'}
        gradient: {type: string, enum: [exact, finite_difference, none], description: 'Optimisation only: how derivatives were obtained (none for derivative-free NLopt algorithms).'}
        points: {type: integer, description: 'Sweep only: grid points in all.'}
        points_done: {type: integer, description: 'Sweep only: grid points finished.'}
        threads: {type: integer, description: 'Sweep only.'}
    SensitivityRequest:
      type: object
      additionalProperties: false
      description: A PerformanceRequest plus `sensitivity`.
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc: {$ref: '#/components/schemas/PerformanceRequest/properties/hhc'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
        sensitivity:
          type: object
          additionalProperties: false
          properties:
            harmonics:
              allOf: [{$ref: '#/components/schemas/HarmonicList'}]
              maxItems: 32
              default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
            perturbation_deg: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0}
            scheme: {type: string, enum: [forward, central, exact], default: forward}
    SensitivityResponse:
      type: object
      required: [scheme, perturbation_deg, harmonics, units, rows, columns, matrix, baseline, statistics]
      additionalProperties: false
      properties:
        scheme: {type: string, enum: [forward, central, exact]}
        perturbation_deg: {type: [number, 'null'], description: 'null for the exact scheme.'}
        harmonics: {type: array, items: {type: integer}}
        units: {type: string, enum: [per_deg], description: 'Each entry is dz_i / du_j per degree of input.'}
        rows:
          type: array
          items: {type: string}
          description: The z labels (ctx_s_4, ctx_c_4, cty_s_4, ...).
        columns:
          type: array
          items: {type: string, pattern: '^[0-9]+[sc]$'}
          description: 'Inputs: harmonic then s (sine component) or c (cosine component).'
        matrix:
          type: array
          description: Row-major, rows x columns.
          items: {type: array, items: {type: number}}
        baseline: {$ref: '#/components/schemas/PerformanceState'}
        statistics: {$ref: '#/components/schemas/HhcStatistics'}
        note: {type: string, description: 'Why the scheme used differs from the one asked for (exact derivatives a model such as "vortex" lacks: forward differences instead).'}
        sensitivity: {$ref: '#/components/schemas/SensitivityCacheUse'}
    SensitivityCacheUse:
      type: object
      description: |
        A model without exact derivatives (aerodynamics "vortex"): its finite-difference matrix is kept in the
        serving process, by the case as given, the harmonics, the scheme used and the perturbation (16 matrices,
        the least recently used dropped; not shared between replicas, gone on a restart). `cached`: this answer's
        matrix came from there (no model evaluations for it: statistics count only what this request ran). The
        sensitivity operation and a single-step optimisation share entries.
      required: [cached, key]
      additionalProperties: false
      properties:
        cached: {type: boolean}
        key: {type: string, pattern: '^[0-9a-f]{16}$', description: 'A digest of the key (FNV-1a 64).'}
    OptimisationRequest:
      type: object
      additionalProperties: false
      description: A PerformanceRequest plus `optimisation`. The request's own `hhc` stays part of the baseline; the optimised inputs are added on top.
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc: {$ref: '#/components/schemas/PerformanceRequest/properties/hhc'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
        optimisation:
          type: object
          additionalProperties: false
          properties:
            method: {type: string, enum: [single_step, ipopt, nlopt], default: single_step}
            harmonics:
              allOf: [{$ref: '#/components/schemas/HarmonicList'}]
              maxItems: 8
              default: [3]
            max_amplitude_deg:
              description: A_max, one value for every harmonic or one per harmonic (same order).
              default: 10
              oneOf:
                - {type: number, exclusiveMinimum: 0, maximum: 30}
                - {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 30}}
            reference_z:
              type: array
              items: {type: number}
              description: z_ref, one entry per z entry (default zero).
            output_weights:
              description: Diagonal of Wz, one value or one per z entry (default 1).
              oneOf:
                - {type: number, minimum: 0}
                - {type: array, items: {type: number, minimum: 0}}
            input_weight_per_deg2:
              description: Diagonal of Wu with u in degrees, one value or one per input (sine then cosine per harmonic); default 0.
              oneOf:
                - {type: number, minimum: 0}
                - {type: array, items: {type: number, minimum: 0}}
            constraints:
              type: object
              additionalProperties: false
              properties:
                min_thrust_ratio: {type: number, minimum: 0, maximum: 10, description: 'thrust >= ratio x baseline thrust'}
                min_power_loading_ratio: {type: number, minimum: 0, maximum: 10, description: 'T/P >= ratio x baseline T/P'}
                max_abs_pitch_deg: {type: number, exclusiveMinimum: 0, maximum: 90, description: 'peak |theta_s| <= this'}
            nlopt_algorithm:
              type: string
              enum: [LN_COBYLA, LD_SLSQP, LD_MMA, GN_ISRES]
              default: LD_SLSQP
              description: 'Only with method nlopt. LN_COBYLA derivative-free local, LD_SLSQP and LD_MMA gradient local, GN_ISRES global (stochastic, fixed seed; runs to max_evaluations).'
            tolerance: {type: number, minimum: 1.0e-14, maximum: 0.1, default: 1.0e-8, description: 'Ipopt tol; NLopt relative objective and step tolerance.'}
            constraint_tolerance: {type: number, minimum: 1.0e-12, maximum: 0.1, default: 1.0e-6}
            max_iterations: {type: integer, minimum: 1, maximum: 1000, default: 100, description: Ipopt iterations.}
            max_evaluations: {type: integer, minimum: 1, maximum: 20000, default: 2000, description: NLopt objective evaluations.}
            start: {type: string, enum: [zero, single_step], default: zero}
            gradient: {type: string, enum: [exact, finite_difference], default: exact}
            finite_difference_step_deg: {type: number, minimum: 1.0e-6, maximum: 1, default: 0.05, description: 'Step of the central differences used with gradient finite_difference.'}
            sensitivity_scheme: {type: string, enum: [forward, central, exact], default: exact, description: 'Single step: how T is obtained.'}
            perturbation_deg: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0, description: 'Single step: difference step for T.'}
            rank_tolerance: {type: number, minimum: 0, exclusiveMaximum: 1, default: 1.0e-10, description: 'Singular values below this fraction of the largest are dropped from the pseudo-inverse.'}
            seed: {type: integer, minimum: 0, maximum: 2147483647, description: GN_ISRES random seed.}
    Reduction:
      type: object
      required: [value, percent, definition]
      additionalProperties: false
      properties:
        value: {type: number}
        percent: {type: number}
        definition: {type: string}
    Reductions:
      type: object
      description: Both reductions, each labelled (MODEL.md 7).
      required: [j, v]
      additionalProperties: false
      properties:
        j: {$ref: '#/components/schemas/Reduction'}
        v: {$ref: '#/components/schemas/Reduction'}
    OptimisationResponse:
      type: object
      required: [method, status, message, inputs, baseline, optimised, objective, reduction, ratios, constraints, statistics]
      additionalProperties: false
      properties:
        method: {type: string, enum: [single_step, ipopt, nlopt]}
        nlopt_algorithm: {type: string, enum: [LN_COBYLA, LD_SLSQP, LD_MMA, GN_ISRES], description: With method nlopt.}
        status:
          type: string
          enum: [converged, iteration_limit, infeasible, failed]
          description: 'iteration_limit: the best point found is returned. infeasible: no point satisfying every constraint was found (a single step does not enforce constraints and reports a violating re-run as infeasible).'
        message: {type: string}
        inputs:
          type: array
          description: The optimised HHC inputs (added to the request's own hhc), one per harmonic.
          items: {$ref: '#/components/schemas/HarmonicInputResolved'}
        baseline: {$ref: '#/components/schemas/PerformanceState'}
        optimised: {$ref: '#/components/schemas/PerformanceState'}
        objective:
          type: object
          required: [definition, baseline_j, optimised_j, baseline_v, optimised_v, input_penalty]
          additionalProperties: false
          properties:
            definition: {type: string}
            baseline_j: {type: number, description: 'U^T Wz U at the baseline (= vibration.j with the defaults).'}
            optimised_j: {type: number}
            baseline_v: {type: number}
            optimised_v: {type: number}
            input_penalty: {type: number, description: 'u^T Wu u at the optimum.'}
        reduction: {$ref: '#/components/schemas/Reductions'}
        ratios:
          type: object
          description: Optimised over baseline.
          required: [thrust, power, power_loading]
          additionalProperties: false
          properties:
            thrust: {type: [number, 'null']}
            power: {type: [number, 'null']}
            power_loading: {type: [number, 'null']}
        constraints:
          type: array
          items:
            type: object
            required: [name, value, limit, kind, satisfied]
            additionalProperties: false
            properties:
              name: {type: string, description: 'amplitude_<n> (deg), min_thrust_ratio, min_power_loading_ratio, max_abs_pitch (deg).'}
              value: {type: number}
              limit: {type: number}
              kind: {type: string, enum: [min, max]}
              satisfied: {type: boolean}
        linear_prediction:
          type: object
          description: Single step only. The linear prediction z_bl + T u beside the actual re-run (`optimised`).
          required: [z, j, v, reduction]
          additionalProperties: false
          properties:
            z: {type: array, items: {type: number}}
            j: {type: number}
            v: {type: number}
            reduction: {$ref: '#/components/schemas/Reductions'}
        statistics: {$ref: '#/components/schemas/HhcStatistics'}
        sensitivity: {$ref: '#/components/schemas/SensitivityCacheUse'}
    SweepRequest:
      type: object
      additionalProperties: false
      description: A PerformanceRequest plus `sweep`. At most 100000 grid points.
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc: {$ref: '#/components/schemas/PerformanceRequest/properties/hhc'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
        sweep:
          type: object
          additionalProperties: false
          properties:
            harmonics:
              allOf: [{$ref: '#/components/schemas/HarmonicList'}]
              maxItems: 32
              default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
            amplitudes_deg:
              type: object
              additionalProperties: false
              description: count values from min to max inclusive.
              properties:
                min: {type: number, minimum: 0, maximum: 30, default: 0}
                max: {type: number, minimum: 0, maximum: 30, default: 10}
                count: {type: integer, minimum: 1, maximum: 1000, default: 11}
            phase_count: {type: integer, minimum: 1, maximum: 3600, default: 24, description: 'Phases over one period [0, 360/n) deg.'}
    SweepGrid:
      type: array
      description: 'Rows: amplitudes_deg; columns: phases_deg. null where a cancelled sweep did not reach.'
      items: {type: array, items: {type: [number, 'null']}}
    SweepResult:
      type: object
      description: The result of a sweep (the document `cyclo sweep` prints; a finished sweep job's result).
      required: [status, definitions, baseline, harmonics, statistics]
      additionalProperties: false
      properties:
        status: {type: string, enum: [completed, cancelled]}
        definitions:
          type: object
          required: [j, v, reduction_j, reduction_v, grid]
          additionalProperties: false
          properties:
            j: {type: string}
            v: {type: string}
            reduction_j: {type: string}
            reduction_v: {type: string}
            grid: {type: string}
        baseline: {$ref: '#/components/schemas/PerformanceState'}
        harmonics:
          type: array
          items:
            type: object
            required: [harmonic, amplitudes_deg, phases_deg, j, v, reduction_j, reduction_v, best]
            additionalProperties: false
            properties:
              harmonic: {type: integer, minimum: 1}
              amplitudes_deg: {type: array, items: {type: number}}
              phases_deg: {type: array, items: {type: number}}
              j: {$ref: '#/components/schemas/SweepGrid'}
              v: {$ref: '#/components/schemas/SweepGrid'}
              reduction_j: {$ref: '#/components/schemas/SweepGrid'}
              reduction_v: {$ref: '#/components/schemas/SweepGrid'}
              best:
                description: The lowest-J grid point (null if none finished).
                oneOf:
                  - type: 'null'
                  - type: object
                    required: [amplitude_deg, phase_deg, sine_deg, cosine_deg, j, v, reduction_j, reduction_v]
                    additionalProperties: false
                    properties:
                      amplitude_deg: {type: number}
                      phase_deg: {type: number}
                      sine_deg: {type: number}
                      cosine_deg: {type: number}
                      j: {type: number}
                      v: {type: number}
                      reduction_j: {type: number}
                      reduction_v: {type: number}
        statistics: {$ref: '#/components/schemas/HhcStatistics'}
    CaseDocument:
      type: object
      additionalProperties: false
      description: A performance request's members (the plant; the controller model's merge patch).
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc: {$ref: '#/components/schemas/PerformanceRequest/properties/hhc'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
    NumberOrPerZ:
      description: One number for every z entry, or one per z entry (4 x vibration_harmonics).
      oneOf:
        - {type: number}
        - {type: array, items: {type: number}}
    CampaignSimulationRequest:
      type: object
      additionalProperties: false
      properties:
        plant: {$ref: '#/components/schemas/CaseDocument'}
        controller_model:
          allOf: [{$ref: '#/components/schemas/CaseDocument'}]
          description: The plant's document with these members changed (RFC 7386); absent = the plant. Its z must be the plant's.
        rig:
          type: object
          additionalProperties: false
          properties:
            measurement_sd:
              allOf: [{$ref: '#/components/schemas/NumberOrPerZ'}]
              description: 'Standard deviation of each measured z entry, z units (force coefficients), each in [0, 1]; default 0.'
            cam_error_deg: {type: number, minimum: 0, maximum: 5, default: 0, description: Standard deviation of each applied input's error.}
            gains:
              type: array
              description: 'The rig''s uncorrected transfer function: one complex gain per (sine, cosine) pair of z; default 1.'
              items:
                type: object
                additionalProperties: false
                properties:
                  magnitude: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1}
                  phase_deg: {type: number, minimum: -360, maximum: 360, default: 0}
            matrix_scheme: {type: string, enum: [exact, central], default: exact, description: "The plant's true matrix, for the matrix error."}
        start:
          type: object
          additionalProperties: false
          properties:
            strategy: {type: string, enum: [model_matrix, perturbations], default: model_matrix}
            perturbation_deg: {type: number, exclusiveMinimum: 0, maximum: 30, default: 3, description: Only with perturbations.}
            both_signs: {type: boolean, default: false, description: Only with perturbations.}
        controller:
          type: object
          additionalProperties: false
          properties:
            identification: {type: string, enum: [fixed, batch, rls, kalman], default: rls}
            update: {type: string, enum: [deterministic, cautious], default: deterministic}
            harmonics:
              allOf: [{$ref: '#/components/schemas/HarmonicList'}]
              maxItems: 8
              default: [3]
            max_amplitude_deg: {oneOf: [{type: number}, {type: array, items: {type: number}}], default: 10, description: 'Per harmonic or one for all, in (0, 30].'}
            max_step_deg: {oneOf: [{type: number}, {type: array, items: {type: number}}], description: 'Largest change per harmonic and run; default none.'}
            reference_z: {$ref: '#/components/schemas/NumberOrPerZ'}
            output_weights: {$ref: '#/components/schemas/NumberOrPerZ'}
            input_weight_per_deg2: {oneOf: [{type: number}, {type: array, items: {type: number}}]}
            step_weight_per_deg2: {oneOf: [{type: number}, {type: array, items: {type: number}}]}
            measurement_sd:
              allOf: [{$ref: '#/components/schemas/NumberOrPerZ'}]
              description: "What the controller assumes, in (0, 1]; default the rig's (1e-6 where the rig has none)."
            start_matrix_sd_fraction: {type: number, minimum: 0, maximum: 100, default: 0.5}
            forgetting_factor: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1, description: rls only.}
            process_sd_matrix_fraction: {type: number, minimum: 0, maximum: 10, default: 0.02, description: kalman only.}
            process_sd_z0_fraction: {type: number, minimum: 0, maximum: 10, default: 0.02, description: kalman only.}
            target_reduction_j: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.99}
            stall_iterations: {type: integer, minimum: 1, maximum: 100, default: 3}
            stall_tolerance: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.05}
            divergence_factor: {type: number, exclusiveMinimum: 1, maximum: 1000000, default: 4}
            max_iterations: {type: integer, minimum: 1, maximum: 100, default: 20}
            rank_tolerance: {type: number, minimum: 0, exclusiveMaximum: 1, default: 1.0e-10}
        seeds:
          type: object
          additionalProperties: false
          properties:
            first: {type: integer, minimum: 0, maximum: 2147483647, default: 1}
            count: {type: integer, minimum: 1, maximum: 1000, default: 1, description: More than one adds the Monte Carlo summary.}
    CamsPerLevel:
      type: object
      description: 'Per reduction of the true V (50, 90, 99 %): cams after the baseline; null when never.'
      required: ['50', '90', '99']
      additionalProperties: false
      properties:
        '50': {type: [integer, 'null']}
        '90': {type: [integer, 'null']}
        '99': {type: [integer, 'null']}
    CampaignSimulationResult:
      type: object
      description: The result of a campaign simulation (the document `cyclo simulate-campaign` prints).
      required: [status, units, labels, statistics]
      additionalProperties: false
      properties:
        status: {type: string, enum: [done, cancelled]}
        units:
          type: object
          required: [z, force_reference_n]
          additionalProperties: false
          properties:
            z: {type: string}
            force_reference_n: {type: number, description: 'N per z unit (rho A_R (omega R)^2).'}
        labels: {type: array, items: {type: string}}
        campaign:
          type: object
          description: The campaign of the first seed (absent when cancelled during the Monte Carlo).
          required: [status, message, runs, totals, statistics, seed]
          additionalProperties: false
          properties:
            status: {type: string, enum: [target_reached, no_progress, diverged, iteration_limit, cancelled, failed]}
            message: {type: string}
            seed: {type: integer}
            runs:
              type: array
              items:
                type: object
                required: [kind, inputs, applied_inputs, j_measured, v_measured, j_true, v_true, predicted_j, predicted_j_sd, matrix_error, z_measured, thrust_n, power_w, power_loading_n_per_w, converged]
                additionalProperties: false
                properties:
                  kind: {type: string, enum: [baseline, perturbation, control]}
                  inputs: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
                  applied_inputs: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
                  j_measured: {type: number}
                  v_measured: {type: number}
                  j_true: {type: number}
                  v_true: {type: number}
                  predicted_j: {type: [number, 'null'], description: The controller's prediction for a control run.}
                  predicted_j_sd: {type: [number, 'null']}
                  matrix_error: {type: [number, 'null'], description: "|T_est - T_plant|_F / |T_plant|_F after this run; null while not identified."}
                  z_measured: {type: array, items: {type: number}}
                  thrust_n: {type: number}
                  power_w: {type: number}
                  power_loading_n_per_w: {type: number}
                  converged: {type: boolean}
            totals:
              type: object
              required: [cams, perturbation_cams, control_iterations, cams_to_v_reduction, reduction_v_final, reduction_j_final, power_loading_change, start_matrix_error]
              additionalProperties: false
              properties:
                cams: {type: integer}
                perturbation_cams: {type: integer}
                control_iterations: {type: integer}
                cams_to_v_reduction: {$ref: '#/components/schemas/CamsPerLevel'}
                reduction_v_final: {type: number}
                reduction_j_final: {type: number}
                power_loading_change: {type: number, description: PL_last / PL_baseline - 1 (true).}
                start_matrix_error: {type: [number, 'null']}
            statistics:
              type: object
              required: [model_evaluations, plant_evaluations, controller_model_evaluations]
              additionalProperties: false
              properties:
                model_evaluations: {type: integer}
                plant_evaluations: {type: integer}
                controller_model_evaluations: {type: integer}
        monte_carlo:
          type: object
          required: [seeds, finished, reached, median_cams, p90_cams, median_cams_printed, median_reduction_v_final, median_power_loading_change, outcomes, definition]
          additionalProperties: false
          properties:
            seeds: {type: integer}
            finished: {type: integer}
            reached: {$ref: '#/components/schemas/CamsPerLevel'}
            median_cams: {$ref: '#/components/schemas/CamsPerLevel'}
            p90_cams: {$ref: '#/components/schemas/CamsPerLevel'}
            median_cams_printed: {type: number}
            median_reduction_v_final: {type: number}
            median_power_loading_change: {type: number}
            outcomes: {type: object, additionalProperties: {type: integer}}
            definition: {type: string}
        statistics:
          type: object
          required: [model_evaluations]
          additionalProperties: false
          properties:
            model_evaluations: {type: integer}
    Job:
      type: object
      description: |
        An asynchronous job: a sweep, a campaign simulation, or a performance, optimisation or sensitivity sent
        with `Prefer: respond-async`.
        state: queued -> running -> succeeded | failed | cancelled. progress is 0..1. A succeeded job has
        `result` (a SweepResult, CampaignSimulationResult, OptimisationResponse, SensitivityResponse or
        PerformanceResponse by kind; a performance result's flow pictures as links); a
        cancelled sweep has the
        partial result its work returned; a failed job has `error` (too_much_work when it passed
        --job-deadline-s). Jobs that were queued or running when the service stopped (or was killed) are failed
        with error code `interrupted` when it starts again.
        With a PostgreSQL database (several replicas, README "Scaling") a job runs in chunks any replica claims (a
        sweep: 50 grid points each; a campaign simulation: 25 seeds each, then its reported campaign; a sensitivity
        matrix by differences: 4 columns each; other kinds: one chunk), progress is chunks done / chunks, a cancel ends the job
        at once (a sweep's result: the chunks finished), a replica that dies loses its chunks' leases and another
        runs them (none is marked interrupted), a chunk that lost its lease 3 times fails the job with
        `chunk_abandoned`, and a finished job says which replicas ran it (`replicas`).
      required: [id, kind, state, progress, created_at, updated_at, links]
      additionalProperties: false
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        kind: {type: string, enum: [sweep, optimisation, sensitivity, campaign_simulation, performance]}
        state: {type: string, enum: [queued, running, succeeded, failed, cancelled]}
        progress: {type: number, minimum: 0, maximum: 1}
        created_at: {type: string, format: date-time}
        updated_at: {type: string, format: date-time}
        links:
          type: object
          required: [self, cancel]
          additionalProperties: false
          properties:
            self: {type: string}
            cancel: {type: string}
        result:
          anyOf:
            - {$ref: '#/components/schemas/SweepResult'}
            - {$ref: '#/components/schemas/OptimisationResponse'}
            - {$ref: '#/components/schemas/SensitivityResponse'}
            - {$ref: '#/components/schemas/CampaignSimulationResult'}
            - {$ref: '#/components/schemas/PerformanceResponse'}
        error:
          type: object
          required: [code, message]
          properties:
            code: {type: string, description: 'A request code (see Error), too_much_work, store_full, interrupted, or internal.'}
            message: {type: string}
            pointer: {type: string}
            errors: {type: array, items: {$ref: '#/components/schemas/Error'}}
        replicas:
          type: array
          description: "A job run in chunks on PostgreSQL (finished): each replica's share, by replica id."
          items:
            type: object
            required: [replica, chunks, points]
            additionalProperties: false
            properties:
              replica: {type: string, description: '--replica-id (default host:pid:random)'}
              chunks: {type: integer, minimum: 1}
              points: {type: integer, minimum: 0, description: "The grid points of a sweep, the seeds of a campaign simulation it ran (0 for other kinds)."}
    Cam:
      type: object
      description: A stored cam.
      required: [id, created_at, links, manifest]
      additionalProperties: false
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        created_at: {type: string, format: date-time}
        label: {type: ['string', 'null'], maxLength: 120, description: 'The cam''s label (null: none); PATCH /v1/cams/{id} edits it.'}
        notes: {type: ['string', 'null'], maxLength: 4000, description: 'The cam''s notes (null: none).'}
        links:
          type: object
          required: [self, stl, dxf, preview, departure]
          additionalProperties: false
          properties:
            self: {type: string}
            stl: {type: string}
            dxf: {type: string}
            preview: {type: string}
            departure: {type: string}
            3mf: {type: string, description: 'The 3MF package (GET /v1/cams/{id}/cam.3mf); absent when the cam has none.'}
            loads: {type: string, description: 'The loads plot (GET /v1/cams/{id}/loads.svg); absent when the manifest has no loads.'}
        manifest: {$ref: '#/components/schemas/CamManifest'}
    CamList:
      type: object
      required: [items, next_cursor, next]
      additionalProperties: false
      properties:
        items: {type: array, items: {$ref: '#/components/schemas/Cam'}}
        next_cursor: {type: [string, 'null'], description: Pass as cursor for the next (older) page; null on the last page.}
        next: {type: [string, 'null'], description: The next page's URL.}
    CamPreview:
      type: object
      required: [manifest, preview_svg, departure_svg]
      additionalProperties: false
      properties:
        manifest: {$ref: '#/components/schemas/CamManifest'}
        preview_svg: {type: string, description: The plan view (image/svg+xml text).}
        departure_svg: {type: string}
    Health:
      type: object
      required: [status, schema_version, store, uptime_s]
      additionalProperties: false
      properties:
        status: {type: string, const: ok}
        schema_version: {type: integer, description: The store's schema version.}
        store: {type: string, enum: [sqlite, postgresql], description: "The store's backend (--database)."}
        uptime_s: {type: number}
    HealthUnavailable:
      type: object
      required: [status, store, reason, uptime_s]
      additionalProperties: false
      properties:
        status: {type: string, const: unavailable}
        store: {type: string, enum: [sqlite, postgresql]}
        reason: {type: string, description: Why the store did not answer (the database's password never shown).}
        uptime_s: {type: number}
    RecordUnits:
      type: object
      additionalProperties: false
      required: [time, force, torque]
      description: Units of the channels; stated, never assumed.
      properties:
        time: {type: string, enum: [s, ms]}
        force: {type: string, enum: [N, kN, lbf, kgf]}
        torque: {type: string, enum: ['N m', 'N mm', 'lbf in']}
        angle: {type: string, enum: [rad, deg], description: 'Encoder angle unit (records with "angle").'}
    Record:
      type: object
      additionalProperties: false
      required: [units]
      description: |
        Samples as arrays (time, fx, fy, mz and pulse or angle) or as `csv` text whose header line names the
        columns (time, fx, fy, mz, pulse, angle). Mz is the shaft torque about +Z, positive when driving.
      properties:
        units: {$ref: '#/components/schemas/RecordUnits'}
        time: {type: array, items: {type: number}}
        fx: {type: array, items: {type: number}}
        fy: {type: array, items: {type: number}}
        mz: {type: array, items: {type: number}}
        pulse: {type: array, items: {type: number}, description: 'Once-per-revolution signal; rising edges through its mid level mark pulse_azimuth_deg.'}
        angle: {type: array, items: {type: number}, description: 'Encoder angle, wrapped or cumulative.'}
        csv: {type: string}
        pulse_azimuth_deg: {type: number, minimum: -360, maximum: 360, default: 0}
    TransferFunctionInput:
      type: object
      additionalProperties: false
      description: |
        A table or shaker records (single-frequency output/input ratio at each test frequency). An axis of a
        resolved calibration (CalibrationTable) reads as a table: its source, min_hz, max_hz and
        near_resonance_hz are recomputed from the points.
      properties:
        source: {type: string, enum: [table, shaker]}
        min_hz: {type: number}
        max_hz: {type: number}
        near_resonance_hz: {type: array, items: {type: number}}
        points:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [frequency_hz, magnitude, phase_deg]
            properties:
              frequency_hz: {type: number, minimum: 0}
              magnitude: {type: number, exclusiveMinimum: 0}
              phase_deg: {type: number}
        shaker:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [frequency_hz, units, time, input, output]
            properties:
              frequency_hz: {type: number, exclusiveMinimum: 0}
              units:
                type: object
                additionalProperties: false
                required: [time, force]
                properties:
                  time: {type: string, enum: [s, ms]}
                  force: {type: string, enum: [N, kN, lbf, kgf]}
              time: {type: array, items: {type: number}}
              input: {type: array, items: {type: number}}
              output: {type: array, items: {type: number}}
    ReductionRequest:
      type: object
      additionalProperties: false
      required: [record]
      properties:
        record: {$ref: '#/components/schemas/Record'}
        tare_before: {$ref: '#/components/schemas/Record'}
        tare_after: {$ref: '#/components/schemas/Record'}
        air: {$ref: '#/components/schemas/Air'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        reduction:
          type: object
          additionalProperties: false
          properties:
            bins: {type: integer, minimum: 36, maximum: 7200, default: 360}
            harmonics: {type: integer, minimum: 1, maximum: 64, default: 16}
            min_revolutions: {type: integer, minimum: 1, default: 2}
            max_period_deviation: {type: number, minimum: 0.01, maximum: 1, default: 0.25,
                                   description: 'A revolution longer or shorter than the median by more is a missing or spurious pulse.'}
            vibration_harmonics: {type: integer, minimum: 1, maximum: 8, default: 4}
        calibration:
          description: |
            Transfer functions per axis given inline (at least one axis), or the name of a stored calibration
            (POST /v1/calibrations; `cyclo reduce` takes inline ones only).
          oneOf:
            - type: object
              additionalProperties: false
              minProperties: 1
              properties:
                fx: {$ref: '#/components/schemas/TransferFunctionInput'}
                fy: {$ref: '#/components/schemas/TransferFunctionInput'}
                mz: {$ref: '#/components/schemas/TransferFunctionInput'}
            - {$ref: '#/components/schemas/CalibrationName'}
    MeasuredHarmonic:
      type: object
      additionalProperties: false
      required: [n, sine, cosine, amplitude, phase_deg, sine_ci95, cosine_ci95, amplitude_ci95]
      properties:
        n: {type: integer}
        sine: {type: number}
        cosine: {type: number}
        amplitude: {type: number}
        phase_deg: {type: number}
        sine_ci95: {type: number, description: '95 % half-width, 1.96 sigma / sqrt(N)'}
        cosine_ci95: {type: number}
        amplitude_ci95: {type: number}
    CorrectedHarmonic:
      type: object
      additionalProperties: false
      required: [n, frequency_hz, sine, cosine, amplitude, phase_deg, amplitude_ci95, h_magnitude, h_phase_deg, near_resonance]
      properties:
        n: {type: integer}
        frequency_hz: {type: number}
        sine: {type: number}
        cosine: {type: number}
        amplitude: {type: number}
        phase_deg: {type: number}
        amplitude_ci95: {type: number}
        h_magnitude: {type: number}
        h_phase_deg: {type: number}
        near_resonance: {type: boolean}
    ReducedChannel:
      type: object
      additionalProperties: false
      required: [unit, harmonics, phase_average]
      properties:
        unit: {type: string}
        harmonics: {type: array, items: {$ref: '#/components/schemas/MeasuredHarmonic'}}
        phase_average:
          type: object
          additionalProperties: false
          required: [azimuth_deg, mean, scatter]
          properties:
            azimuth_deg: {type: array, items: {type: number}}
            mean: {type: array, items: {type: number}}
            scatter: {type: array, items: {type: number}, description: 'Standard deviation over revolutions, per bin.'}
    ReductionResponse:
      type: object
      additionalProperties: false
      required: [revolutions, speed, air, tare, mean, channels, vibration]
      properties:
        revolutions: {type: integer}
        speed:
          type: object
          additionalProperties: false
          required: [rpm_mean, rpm_std, rpm_min, rpm_max]
          properties:
            rpm_mean: {type: number}
            rpm_std: {type: number}
            rpm_min: {type: number}
            rpm_max: {type: number}
        air:
          type: object
          additionalProperties: false
          required: [density_kg_m3, source]
          properties:
            density_kg_m3: {type: number}
            source: {type: string, enum: [measured, default]}
        tare:
          type: object
          additionalProperties: false
          required: [applied, fx_n, fy_n, mz_n_m, drift_fx_n, drift_fy_n, drift_mz_n_m]
          properties:
            applied: {type: boolean}
            fx_n: {type: number}
            fy_n: {type: number}
            mz_n_m: {type: number}
            drift_fx_n: {type: number, description: 'tare after - tare before'}
            drift_fy_n: {type: number}
            drift_mz_n_m: {type: number}
        mean:
          type: object
          additionalProperties: false
          required: [fx_n, fy_n, mz_n_m, thrust_n, thrust_direction_deg, power_w, ct, cp, power_loading_n_per_w]
          properties:
            fx_n: {type: number}
            fy_n: {type: number}
            mz_n_m: {type: number}
            thrust_n: {type: number}
            thrust_direction_deg: {type: number}
            power_w: {type: number}
            ct: {type: number}
            cp: {type: number}
            power_loading_n_per_w: {type: number}
        channels:
          type: object
          additionalProperties: false
          required: [fx, fy, mz]
          properties:
            fx: {$ref: '#/components/schemas/ReducedChannel'}
            fy: {$ref: '#/components/schemas/ReducedChannel'}
            mz: {$ref: '#/components/schemas/ReducedChannel'}
        corrected:
          type: object
          additionalProperties: false
          properties:
            fx: {type: array, items: {$ref: '#/components/schemas/CorrectedHarmonic'}}
            fy: {type: array, items: {$ref: '#/components/schemas/CorrectedHarmonic'}}
            mz: {type: array, items: {$ref: '#/components/schemas/CorrectedHarmonic'}}
        calibration:
          type: object
          description: Present with `corrected`, the calibration that corrected them.
          additionalProperties: false
          required: [name, axes]
          properties:
            name: {type: [string, 'null'], description: 'The stored calibration; null when given inline.'}
            axes: {type: array, items: {type: string, enum: [fx, fy, mz]}}
        vibration:
          type: object
          additionalProperties: false
          required: [labels, z, j, v, source]
          properties:
            labels: {type: array, items: {type: string}}
            z: {type: array, items: {type: number}}
            j: {type: number}
            v: {type: number}
            source: {type: string, enum: [measured, corrected]}
    MeasuredZ:
      type: object
      additionalProperties: false
      required: [z]
      description: A measured vibration vector; a reduction response's `vibration` object may be passed as it is.
      properties:
        z: {type: array, items: {type: number}}
        labels: {type: array, items: {type: string}}
        j: {type: number}
        v: {type: number}
        source: {type: string}
    IdentificationRequest:
      type: object
      additionalProperties: false
      description: A performance request (the rotor and operating point the runs were made at) plus `identification`.
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        hhc:
          type: array
          items: {$ref: '#/components/schemas/HarmonicInput'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
        identification:
          type: object
          additionalProperties: false
          required: [baseline, runs]
          properties:
            harmonics: {type: array, items: {type: integer, minimum: 1}, default: [3]}
            baseline: {$ref: '#/components/schemas/MeasuredZ'}
            runs:
              type: array
              items:
                type: object
                additionalProperties: false
                required: [hhc, z]
                properties:
                  hhc: {type: array, items: {$ref: '#/components/schemas/HarmonicInput'}}
                  z: {type: array, items: {type: number}}
                  labels: {type: array, items: {type: string}}
                  j: {type: number}
                  v: {type: number}
                  source: {type: string}
            reference_z: {type: array, items: {type: number}}
            compare_model: {type: boolean, default: true}
    IdentificationResponse:
      type: object
      additionalProperties: false
      required: [rows, columns, matrix, fit, single_step]
      properties:
        rows: {type: array, items: {type: string}}
        columns: {type: array, items: {type: string}}
        matrix: {type: array, items: {type: array, items: {type: number}}, description: 'Identified dz/du, per degree.'}
        fit:
          type: object
          additionalProperties: false
          required: [runs, residual_rms, residual_norm, condition_number]
          properties:
            runs: {type: integer}
            residual_rms: {type: number}
            residual_norm: {type: array, items: {type: number}}
            condition_number: {type: number}
        single_step:
          type: object
          additionalProperties: false
          required: [inputs, predicted_z, baseline_j, predicted_j, reduction, rank]
          properties:
            inputs: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
            predicted_z: {type: array, items: {type: number}}
            baseline_j: {type: number}
            predicted_j: {type: number}
            reduction:
              type: object
              additionalProperties: false
              required: [j, v]
              properties:
                j: {type: number, description: '1 - J_predicted / J_baseline'}
                v: {type: number, description: '1 - V_predicted / V_baseline'}
            rank: {type: integer}
        model:
          type: object
          additionalProperties: false
          required: [matrix, relative_difference, baseline_z, at_single_step]
          properties:
            matrix: {type: array, items: {type: array, items: {type: number}}, description: "The model's exact dz/du, per degree."}
            relative_difference: {type: number, description: '|T_identified - T_model| / |T_model| (Frobenius)'}
            baseline_z: {type: array, items: {type: number}}
            at_single_step: {$ref: '#/components/schemas/Vibration'}
    CampaignCase:
      type: object
      additionalProperties: false
      description: A performance request without hhc (each run states its own inputs).
      properties:
        operating_point: {$ref: '#/components/schemas/OperatingPoint'}
        rotor: {$ref: '#/components/schemas/Rotor'}
        air: {$ref: '#/components/schemas/Air'}
        model: {$ref: '#/components/schemas/ModelOptions'}
    CampaignRequest:
      type: object
      additionalProperties: false
      required: [name, case]
      properties:
        name: {type: string, minLength: 1, maxLength: 200}
        case: {$ref: '#/components/schemas/CampaignCase'}
        harmonics: {type: array, maxItems: 8, items: {type: integer, minimum: 1, maximum: 64}, default: [3], description: The harmonics identified.}
        calibration:
          allOf: [{$ref: '#/components/schemas/CalibrationName'}]
          description: A stored calibration the runs' reductions use unless a run's reduction gives its own.
    CampaignLinks:
      type: object
      required: [self, runs, identification, controller, perturbation_cams, confirmation_cams]
      additionalProperties: false
      properties:
        self: {type: string}
        runs: {type: string}
        identification: {type: string}
        controller: {type: string}
        perturbation_cams: {type: string}
        confirmation_cams: {type: string}
    Campaign:
      type: object
      required: [id, created_at, name, case, harmonics, calibration, controller, run_count, links]
      additionalProperties: false
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        created_at: {type: string, format: date-time}
        name: {type: string}
        case: {$ref: '#/components/schemas/CampaignCase'}
        harmonics: {type: array, items: {type: integer}}
        calibration: {type: [string, 'null'], description: 'The default calibration of its runs'' reductions.'}
        controller:
          description: The closed-loop settings its identification runs (PUT .../controller), or null for the batch identification.
          oneOf: [{type: 'null'}, {$ref: '#/components/schemas/CampaignController'}]
        run_count: {type: integer, minimum: 0}
        links: {$ref: '#/components/schemas/CampaignLinks'}
    CampaignList:
      type: object
      required: [items, next_cursor, next]
      additionalProperties: false
      properties:
        items: {type: array, items: {$ref: '#/components/schemas/Campaign'}}
        next_cursor: {type: [string, 'null'], description: Pass as cursor for the next (older) page; null on the last page.}
        next: {type: [string, 'null'], description: The next page's URL.}
    CampaignRunRequest:
      type: object
      additionalProperties: false
      required: [kind]
      description: Exactly one of `vibration` and `reduction`.
      properties:
        kind: {type: string, enum: [baseline, perturbation, optimum, other]}
        hhc:
          type: array
          maxItems: 16
          items: {$ref: '#/components/schemas/HarmonicInput'}
          description: The inputs the run was made with; a baseline has none at the identified harmonics.
        cam_id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$', description: A stored cam the run used.}
        vibration: {$ref: '#/components/schemas/MeasuredZ'}
        reduction: {$ref: '#/components/schemas/ReductionRequest'}
      oneOf:
        - {required: [vibration]}
        - {required: [reduction]}
    MeasuredVibration:
      type: object
      additionalProperties: false
      required: [labels, z, j, v, source]
      description: A run's measured vibration; source is "posted" (or what the run gave), "measured" or "corrected" for a reduced record.
      properties:
        labels: {type: array, items: {type: string}}
        z: {type: array, items: {type: number}}
        j: {type: number, minimum: 0}
        v: {type: number, minimum: 0}
        source: {type: string}
    CampaignRun:
      type: object
      additionalProperties: false
      required: [id, created_at, kind, hhc, cam_id, reduced, measured, model]
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        created_at: {type: string, format: date-time}
        kind: {type: string, enum: [baseline, perturbation, optimum, other]}
        hhc: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
        cam_id: {type: [string, 'null']}
        reduced: {type: boolean, description: The run was posted as a record and the reduction is stored with it.}
        measured: {$ref: '#/components/schemas/MeasuredVibration'}
        model: {$ref: '#/components/schemas/Vibration'}
        warnings:
          type: array
          description: |
            In the answer to POST /v1/campaigns/{id}/runs only (not stored): the record's plausibility warnings.
            implausible_force: the reduced record's mean thrust is outside 1/3 to 3 times the model's mean thrust at
            the run's inputs (a force unit, a missing tare or a channel's wiring).
          items: {$ref: '#/components/schemas/RunWarning'}
    RunWarning:
      type: object
      additionalProperties: false
      required: [code, pointer, message]
      properties:
        code: {type: string, enum: [implausible_force]}
        pointer: {type: string, description: The member of the run request the warning is about.}
        message: {type: string}
        measured_thrust_n: {type: number}
        model_thrust_n: {type: number}
    CampaignDetail:
      type: object
      required: [id, created_at, name, case, harmonics, calibration, controller, run_count, links, runs, cams, mass_moment]
      additionalProperties: false
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        created_at: {type: string, format: date-time}
        name: {type: string}
        case: {$ref: '#/components/schemas/CampaignCase'}
        harmonics: {type: array, items: {type: integer}}
        calibration: {type: [string, 'null']}
        controller:
          oneOf: [{type: 'null'}, {$ref: '#/components/schemas/CampaignController'}]
        run_count: {type: integer, minimum: 0}
        links: {$ref: '#/components/schemas/CampaignLinks'}
        runs: {type: array, items: {$ref: '#/components/schemas/CampaignRun'}}
        cams:
          type: array
          description: The cams ordered from the campaign (perturbation and confirmation sets, the single step), in the order they were ordered.
          items: {$ref: '#/components/schemas/CampaignCam'}
        mass_moment:
          description: |
            The blade mass moment m x_g the campaign's last identification fitted, kept with the campaign (no model
            is run to show it): null when never identified; as identified while the campaign's runs are the ones it
            used; "stale" (with the record under "identified") once a run was added or deleted since, until the next
            identification computes it again.
          oneOf:
            - {type: 'null'}
            - {$ref: '#/components/schemas/StoredMassMoment'}
            - type: object
              additionalProperties: false
              required: [status, reason, identified]
              properties:
                status: {type: string, enum: [stale]}
                reason: {type: string}
                identified: {$ref: '#/components/schemas/StoredMassMoment'}
    StoredMassMoment:
      type: object
      additionalProperties: false
      required: [status, runs]
      description: What a campaign keeps of an identification's mass moment (CampaignMassMoment without the per-run model z).
      properties:
        status: {type: string, enum: [identified, undetermined]}
        model: {type: string, enum: [case, identified], description: The model that identification's comparisons used.}
        reason: {type: string}
        estimate_kg_m: {type: number}
        sd_kg_m: {type: number, description: The estimate's standard error.}
        ci95_kg_m: {type: number, description: 95 % half-width.}
        dof: {type: integer}
        entries: {type: integer}
        residual_rms: {type: number}
        case_kg_m: {type: number}
        runs: {type: array, items: {type: string}, description: 'The ids of the runs it used, oldest first.'}
        identified_at: {type: string, format: date-time}
    CampaignCam:
      type: object
      additionalProperties: false
      required: [position, kind, cam_id, created_at, stored, hhc]
      properties:
        position: {type: integer, minimum: 0, description: '0, 1, ... in the order the cams were ordered.'}
        kind: {type: string, enum: [perturbation, confirmation, single_step]}
        cam_id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        created_at: {type: string, format: date-time}
        stored: {type: boolean, description: 'False once the cam was deleted (DELETE /v1/cams/{id}); the entry stays.'}
        hhc: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}, description: The inputs the cam carries.}
        component: {type: string, enum: [sine, cosine], description: A perturbation cam's component.}
        amplitude_deg: {type: number, description: The set's amplitude (perturbation and confirmation cams).}
        phase_deg: {type: number, description: A confirmation cam's constant phase.}
        links:
          type: object
          additionalProperties: false
          description: Present while the cam is stored.
          required: [self, stl, dxf, preview, departure]
          properties:
            self: {type: string}
            stl: {type: string}
            dxf: {type: string}
            preview: {type: string}
            departure: {type: string}
            3mf: {type: string, description: The cam's 3MF package; absent when it has none.}
            loads: {type: string, description: The loads plot; absent when the manifest has no loads.}
    CampaignIdentificationRequest:
      type: object
      additionalProperties: false
      properties:
        order_cam: {type: boolean, default: false, description: 'Cut, check and store the cam of the single-step inputs.'}
        cam: {$ref: '#/components/schemas/CamOptions'}
        reference_z: {type: array, items: {type: number}, description: The target vibration (default zero).}
        label:
          allOf: [{$ref: '#/components/schemas/CamLabel'}]
          description: |
            The single-step cam's label, checked as POST /v1/cams checks it (only with "order_cam": true, else 422
            conflicting_fields); with none, the cam is labelled "single step 3/Rev 2.15 deg at 9.12 deg (campaign ID)".
        notes: {$ref: '#/components/schemas/CamNotes'}
        mass_moment:
          type: string
          enum: [case, identified]
          default: case
          description: |
            The model every comparison uses (the model matrix and z, the single-step or next cam): the campaign's
            case as given, or the total hub load with the blade mass moment m x_g the runs identify (`mass_moment`
            of the answer; runs that cannot determine it are then 422 infeasible at /runs).
    CampaignMassMoment:
      type: object
      additionalProperties: false
      required: [status, model]
      description: |
        The blade's mass moment m x_g from every run's measured z by least squares against the aerodynamic model
        (measured z = aerodynamic z + m x_g x inertial z per unit m x_g, MODEL 11.3); sd from the residual
        scatter (noise and aerodynamic-model error alike), ci95 with Student's t. "undetermined" (with the
        reason) when the runs cannot give it, e.g. no pitch motion.
      properties:
        status: {type: string, enum: [identified, undetermined]}
        model: {type: string, enum: [case, identified], description: The model the comparisons used.}
        reason: {type: string}
        estimate_kg_m: {type: number}
        sd_kg_m: {type: number}
        ci95_kg_m: {type: number, description: 95 % half-width.}
        dof: {type: integer}
        entries: {type: integer, description: The z entries fitted (runs x z size).}
        residual_rms: {type: number, description: 'Residual scatter per z entry (z units).'}
        case_kg_m: {type: number, description: "The case's own m x_g (blade_mass_kg x cg_behind_pitch_axis_m)."}
        runs:
          type: array
          items:
            type: object
            additionalProperties: false
            properties:
              run: {type: string}
              residual_norm: {type: number}
              model_z: {type: array, items: {type: number}, description: The aerodynamic z plus the identified inertial part.}
        model_case:
          type: object
          additionalProperties: false
          description: With "identified", the blade and hub load the comparisons used.
          properties:
            blade_mass_kg: {type: number}
            cg_behind_pitch_axis_m: {type: number}
            pitch_inertia_kg_m2: {type: number}
            hub_loads: {type: string, enum: [total]}
    CampaignIdentification:
      type: object
      additionalProperties: false
      required: [campaign_id, baseline_run, perturbation_runs, identification]
      properties:
        campaign_id: {type: string}
        baseline_run: {type: string, description: The baseline run's id.}
        perturbation_runs: {type: array, items: {type: string}, description: 'The perturbation runs used, in order.'}
        identification: {$ref: '#/components/schemas/IdentificationResponse'}
        mass_moment: {$ref: '#/components/schemas/CampaignMassMoment'}
        cam: {$ref: '#/components/schemas/Cam'}
    CampaignController:
      type: object
      additionalProperties: false
      description: |
        A campaign's closed-loop settings: the CampaignSimulationRequest's `controller` members except
        `harmonics` (the campaign's are used), plus `start`.
      properties:
        start: {type: string, enum: [model_matrix, perturbations], default: model_matrix}
        identification: {type: string, enum: [fixed, batch, rls, kalman], default: rls}
        update: {type: string, enum: [deterministic, cautious], default: deterministic}
        max_amplitude_deg: {oneOf: [{type: number}, {type: array, items: {type: number}}], default: 10}
        max_step_deg: {oneOf: [{type: number}, {type: array, items: {type: number}}]}
        reference_z: {$ref: '#/components/schemas/NumberOrPerZ'}
        output_weights: {$ref: '#/components/schemas/NumberOrPerZ'}
        input_weight_per_deg2: {oneOf: [{type: number}, {type: array, items: {type: number}}]}
        step_weight_per_deg2: {oneOf: [{type: number}, {type: array, items: {type: number}}]}
        measurement_sd:
          allOf: [{$ref: '#/components/schemas/NumberOrPerZ'}]
          description: 'Standard deviation of a measured z entry (z units), in (0, 1]; default 1e-4.'
        start_matrix_sd_fraction: {type: number, minimum: 0, maximum: 100, default: 0.5}
        forgetting_factor: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1, description: rls only.}
        process_sd_matrix_fraction: {type: number, minimum: 0, maximum: 10, default: 0.02, description: kalman only.}
        process_sd_z0_fraction: {type: number, minimum: 0, maximum: 10, default: 0.02, description: kalman only.}
        target_reduction_j: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.99}
        stall_iterations: {type: integer, minimum: 1, maximum: 100, default: 3}
        stall_tolerance: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.05}
        divergence_factor: {type: number, exclusiveMinimum: 1, maximum: 1000000, default: 4}
        max_iterations: {type: integer, minimum: 1, maximum: 100, default: 20}
        rank_tolerance: {type: number, minimum: 0, exclusiveMaximum: 1, default: 1.0e-10}
    CampaignControllerStep:
      type: object
      additionalProperties: false
      required: [campaign_id, controller]
      properties:
        campaign_id: {type: string}
        controller:
          type: object
          additionalProperties: false
          required: [identification, update, start, status, baseline_run, runs_used, control_runs, measured_j, estimate, next]
          properties:
            identification: {type: string, enum: [fixed, batch, rls, kalman]}
            update: {type: string, enum: [deterministic, cautious]}
            start: {type: string, enum: [model_matrix, perturbations]}
            status: {type: string, enum: [running, target_reached, no_progress, diverged, iteration_limit], description: The stopping rule on the measured J of the control runs.}
            baseline_run: {type: string}
            runs_used: {type: integer, description: 'The runs replayed, the baseline included.'}
            control_runs: {type: integer}
            measured_j: {type: array, items: {type: number}, description: 'The measured J of the baseline and of each run after it, in order.'}
            estimate:
              type: object
              additionalProperties: false
              required: [identified, columns, units]
              properties:
                identified: {type: boolean}
                columns: {type: array, items: {type: string}}
                units: {type: string, enum: [per_deg]}
                matrix: {type: array, items: {type: array, items: {type: number}}}
                matrix_sd: {type: array, items: {type: array, items: {type: number}}}
                z0: {type: array, items: {type: number}}
                z0_sd: {type: array, items: {type: number}}
            next:
              type: object
              additionalProperties: false
              required: [status, message]
              properties:
                status: {type: string, enum: [ok, needs_runs, failed]}
                message: {type: string}
                inputs: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
                predicted_z: {type: array, items: {type: number}}
                predicted_z_sd: {type: array, items: {type: number}}
                predicted_j: {type: number, description: 'The expected J at the next input (the estimate''s uncertainty included).'}
                predicted_j_sd: {type: number, description: Its standard deviation from the estimator's covariance.}
                predicted_v: {type: number}
                amplitude_limited: {type: boolean}
                step_limited: {type: boolean}
        mass_moment: {$ref: '#/components/schemas/CampaignMassMoment'}
        cam: {$ref: '#/components/schemas/Cam'}
    PerturbationCamsRequest:
      type: object
      additionalProperties: false
      required: [harmonic, amplitudes_deg]
      properties:
        harmonic: {type: integer, minimum: 1, maximum: 64, description: One of the campaign's harmonics.}
        amplitudes_deg: {type: array, minItems: 1, maxItems: 8, items: {type: number, exclusiveMinimum: 0, maximum: 30}}
        cam: {$ref: '#/components/schemas/CamOptions'}
        label:
          allOf: [{$ref: '#/components/schemas/CamLabel'}]
          description: |
            Every cam of the set is stored with this label (and the notes), checked as POST /v1/cams checks them;
            with none, each gets its own: "perturbation 3/Rev sine 2 deg (campaign ID)".
        notes: {$ref: '#/components/schemas/CamNotes'}
    PerturbationCams:
      type: object
      additionalProperties: false
      required: [campaign_id, harmonic, items]
      properties:
        campaign_id: {type: string}
        harmonic: {type: integer}
        items:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [component, amplitude_deg, hhc, cam]
            properties:
              component: {type: string, enum: [sine, cosine]}
              amplitude_deg: {type: number}
              hhc: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
              cam: {$ref: '#/components/schemas/Cam'}
    ConfirmationCamsRequest:
      type: object
      additionalProperties: false
      required: [harmonic, phase_deg, amplitudes_deg]
      properties:
        harmonic: {type: integer, minimum: 1, maximum: 64, description: One of the campaign's harmonics.}
        phase_deg: {type: number, minimum: -3600, maximum: 3600, description: 'The constant phase, theta_n = A sin(n (psi + phase)).'}
        amplitudes_deg: {type: array, minItems: 1, maxItems: 8, items: {type: number, exclusiveMinimum: 0, maximum: 30}}
        cam: {$ref: '#/components/schemas/CamOptions'}
        label:
          allOf: [{$ref: '#/components/schemas/CamLabel'}]
          description: |
            Every cam of the set is stored with this label (and the notes), checked as POST /v1/cams checks them;
            with none, each gets its own: "confirmation 3/Rev 2.2 deg at 9.12 deg (campaign ID)".
        notes: {$ref: '#/components/schemas/CamNotes'}
    ConfirmationCams:
      type: object
      additionalProperties: false
      required: [campaign_id, harmonic, phase_deg, items]
      properties:
        campaign_id: {type: string}
        harmonic: {type: integer}
        phase_deg: {type: number}
        items:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [amplitude_deg, hhc, cam]
            properties:
              amplitude_deg: {type: number}
              hhc: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
              cam: {$ref: '#/components/schemas/Cam'}
    CampaignRunDetail:
      type: object
      additionalProperties: false
      required: [id, created_at, kind, hhc, cam_id, reduced, measured, model, reduction]
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        created_at: {type: string, format: date-time}
        kind: {type: string, enum: [baseline, perturbation, optimum, other]}
        hhc: {type: array, items: {$ref: '#/components/schemas/HarmonicInputResolved'}}
        cam_id: {type: [string, 'null']}
        reduced: {type: boolean}
        measured: {$ref: '#/components/schemas/MeasuredVibration'}
        model: {$ref: '#/components/schemas/Vibration'}
        reduction:
          description: The stored reduction response, or null.
          oneOf:
            - {$ref: '#/components/schemas/ReductionResponse'}
            - {type: 'null'}
    CalibrationName:
      type: string
      pattern: '^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$'
      description: 1 to 64 of A-Z a-z 0-9 . _ -, starting with a letter or digit.
    CalibrationRequest:
      type: object
      additionalProperties: false
      required: [name]
      description: At least one axis.
      properties:
        name: {$ref: '#/components/schemas/CalibrationName'}
        description: {type: string, maxLength: 2000, default: ''}
        fx: {$ref: '#/components/schemas/TransferFunctionInput'}
        fy: {$ref: '#/components/schemas/TransferFunctionInput'}
        mz: {$ref: '#/components/schemas/TransferFunctionInput'}
    CalibrationTable:
      type: object
      additionalProperties: false
      required: [source, min_hz, max_hz, near_resonance_hz, points]
      properties:
        source: {type: string, enum: [table, shaker], description: How the table was given.}
        min_hz: {type: number}
        max_hz: {type: number, description: 'A reduction refuses harmonics n f_rev outside [min_hz, max_hz].'}
        near_resonance_hz:
          type: array
          items: {type: number}
          description: 'Table frequencies where magnitude or phase change sharply (|d ln|H|/d ln f| > 3 or |d phase/d ln f| > 2 rad); harmonics there are flagged.'
        points:
          type: array
          minItems: 2
          items:
            type: object
            additionalProperties: false
            required: [frequency_hz, magnitude, phase_deg]
            properties:
              frequency_hz: {type: number}
              magnitude: {type: number, description: '|F_out| / |F_in|'}
              phase_deg: {type: number, description: 'angle(F_out) - angle(F_in), unwrapped'}
    CalibrationAxes:
      type: object
      additionalProperties: false
      minProperties: 1
      properties:
        fx: {$ref: '#/components/schemas/CalibrationTable'}
        fy: {$ref: '#/components/schemas/CalibrationTable'}
        mz: {$ref: '#/components/schemas/CalibrationTable'}
    Calibration:
      type: object
      additionalProperties: false
      required: [id, name, created_at, description, axes, links]
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        name: {$ref: '#/components/schemas/CalibrationName'}
        created_at: {type: string, format: date-time}
        description: {type: string}
        axes: {$ref: '#/components/schemas/CalibrationAxes'}
        links:
          type: object
          additionalProperties: false
          required: [self]
          properties:
            self: {type: string}
    CalibrationList:
      type: object
      required: [items, next_cursor, next]
      additionalProperties: false
      properties:
        items: {type: array, items: {$ref: '#/components/schemas/Calibration'}}
        next_cursor: {type: [string, 'null'], description: Pass as cursor for the next (older) page; null on the last page.}
        next: {type: [string, 'null'], description: The next page's URL.}
    AerofoilTable:
      type: object
      additionalProperties: false
      required: [reynolds, alpha_deg, cl, cd]
      properties:
        reynolds: {type: number, minimum: 1, maximum: 1.0e9, description: The table's chord Reynolds number.}
        alpha_deg: {type: array, items: {type: number}, description: 'Strictly increasing, -180..180 or 0..180 (mirrored).'}
        cl: {type: array, items: {type: number}}
        cd: {type: array, items: {type: number}}
        cm: {type: array, items: {type: number}, description: 'About the quarter chord, nose up positive; absent: zero.'}
    AerofoilRequest:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {$ref: '#/components/schemas/CalibrationName'}
        description: {type: string, maxLength: 2000, default: ''}
        format: {type: string, enum: [csv, aerodyn, json], default: csv}
        reynolds: {type: number, minimum: 1, maximum: 1.0e9, description: 'csv only (required there).'}
        text: {type: string, description: csv and aerodyn (required there).}
        tables: {type: array, minItems: 1, maxItems: 64, items: {$ref: '#/components/schemas/AerofoilTable'}, description: json only (required there).}
    AerofoilSummary:
      type: object
      additionalProperties: false
      required: [relative_thickness, tables]
      properties:
        relative_thickness: {type: number, description: t / c; 0 when not given.}
        tables:
          type: array
          description: Per table, by increasing Reynolds number (MODEL.md 11.1's fits, as the model uses them).
          items:
            type: object
            additionalProperties: false
            required: [reynolds, rows, alpha_min_deg, alpha_max_deg, has_cm, zero_lift_angle_deg, lift_slope_per_rad,
                       cl_max, alpha_cl_max_deg, cl_min, alpha_cl_min_deg, cd_min, alpha_cd_min_deg]
            properties:
              reynolds: {type: number}
              rows: {type: integer, description: Rows over the full circle (a half table mirrored).}
              alpha_min_deg: {type: number}
              alpha_max_deg: {type: number}
              has_cm: {type: boolean}
              zero_lift_angle_deg: {type: number}
              lift_slope_per_rad: {type: number}
              cl_max: {type: number}
              alpha_cl_max_deg: {type: number}
              cl_min: {type: number}
              alpha_cl_min_deg: {type: number}
              cd_min: {type: number}
              alpha_cd_min_deg: {type: number}
    Aerofoil:
      type: object
      additionalProperties: false
      required: [id, name, created_at, description, summary, links]
      properties:
        id: {type: string, pattern: '^[0-7][0-9A-HJKMNP-TV-Z]{25}$'}
        name: {$ref: '#/components/schemas/CalibrationName'}
        created_at: {type: string, format: date-time}
        description: {type: string}
        summary: {$ref: '#/components/schemas/AerofoilSummary'}
        aerodyn: {type: string, description: 'GET /v1/aerofoils/{name} only: the tables as stored, an AeroDyn v15 airfoil file.'}
        links:
          type: object
          additionalProperties: false
          required: [self, polar]
          properties:
            self: {type: string}
            polar: {type: string}
    AerofoilList:
      type: object
      required: [items, next_cursor, next]
      additionalProperties: false
      properties:
        items: {type: array, items: {$ref: '#/components/schemas/Aerofoil'}}
        next_cursor: {type: [string, 'null'], description: Pass as cursor for the next (older) page; null on the last page.}
        next: {type: [string, 'null'], description: The next page's URL.}
    AerofoilResponseRequest:
      type: object
      additionalProperties: false
      description: Exactly one of time_series and sinusoidal.
      properties:
        aerodynamics: {type: string, enum: [dynamic_stall, quasi_steady_table], default: dynamic_stall}
        dynamic_stall:
          type: object
          additionalProperties: false
          properties:
            formulation: {type: string, enum: [hgm, hgm_vortex, oye], default: hgm}
            f_st: {type: string, enum: [monotone, openfast], default: monotone}
            integrator: {type: string, enum: [indicial, abm4], default: indicial, description: 'abm4: OpenFAST''s integrator (to match its driver).'}
            T_f0: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 3}
            T_p: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 1.7}
            T_V0: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 6}
            T_VL: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 11}
            openfast_tu_limits: {type: boolean, default: false, description: 'Tu limited to [0.001, 50] s as OpenFAST does.'}
        aerofoil:
          description: An inline table, or a stored aerofoil's name (service only); absent, the NACA 0018 tables.
          oneOf:
            - {$ref: '#/components/schemas/InlineAerofoil'}
            - {$ref: '#/components/schemas/CalibrationName'}
        chord_m: {type: number, minimum: 0.001, maximum: 2, default: 0.05}
        substeps: {type: integer, minimum: 1, maximum: 100, default: 1, description: 'Equal steps between samples, inputs interpolated linearly.'}
        kinematic_viscosity_m2_s: {type: number, minimum: 1.0e-7, maximum: 1.0e-2, default: 1.5e-5}
        reynolds: {type: number, minimum: 1, maximum: 1.0e9, description: One Reynolds number for every sample (instead of V c / nu).}
        time_series:
          type: object
          additionalProperties: false
          description: 'Arrays of one value per sample, or csv: a header naming the same columns, one row per sample.'
          properties:
            time_s: {type: array, items: {type: number}}
            alpha_deg: {type: array, items: {type: number, minimum: -180, maximum: 180}, description: Three-quarter-chord angle of attack.}
            speed_m_s: {type: array, items: {type: number, exclusiveMinimum: 0}}
            pitch_rate_deg_s: {type: array, items: {type: number}}
            alpha_ac_deg: {type: array, items: {type: number}, description: Quarter-chord angle of attack (optional).}
            reynolds: {type: array, items: {type: number}}
            csv: {type: string}
        sinusoidal:
          type: object
          additionalProperties: false
          properties:
            mean_deg: {type: number, minimum: -90, maximum: 90, default: 0}
            amplitude_deg: {type: number, minimum: 0, maximum: 90, default: 10}
            reduced_frequency: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: k = omega c / (2 U).}
            cycles: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 6}
            steps_per_cycle: {type: integer, minimum: 8, maximum: 100000, default: 1440}
            speed_m_s: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 6.8}
    AerofoilResponse:
      type: object
      additionalProperties: false
      required: [aerodynamics, aerofoil, chord_m, samples, reynolds_clamped_samples, units, series]
      properties:
        aerodynamics: {type: string, enum: [dynamic_stall, quasi_steady_table]}
        aerofoil: {type: string}
        chord_m: {type: number}
        samples: {type: integer}
        reynolds_clamped_samples: {type: integer, description: Samples whose Re lay outside the tables' range.}
        units: {type: object}
        dynamic_stall: {type: object, description: The settings used (dynamic_stall only).}
        dynamic_stall_parameters: {$ref: '#/components/schemas/DynamicStallParameters'}
        series:
          type: object
          required: [time_s, alpha_deg, alpha_ac_deg, speed_m_s, pitch_rate_deg_s, reynolds, cl, cd, cm]
          additionalProperties: {type: array}
          properties:
            time_s: {type: array, items: {type: number}}
            alpha_deg: {type: array, items: {type: number}}
            alpha_ac_deg: {type: array, items: {type: number}}
            speed_m_s: {type: array, items: {type: number}}
            pitch_rate_deg_s: {type: array, items: {type: number}}
            reynolds: {type: array, items: {type: number}}
            cl: {type: array, items: {type: number}}
            cd: {type: array, items: {type: number}}
            cm: {type: array, items: {type: number}}
          description: 'One value per sample; dynamic_stall adds cn, cc, alpha_e_deg, f, f_st_alpha_e, ua_weight, vortex_on, x1_rad, x2_rad, x3, x4_f, x5_cn_vortex.'
# --- schemas added by later operations go above this line ---
