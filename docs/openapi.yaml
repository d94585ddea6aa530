openapi: 3.0.3
info:
  title: bassod — the basso job daemon
  version: 0.1.0
  description: >
    Jobs turn a picture, depth map or G-code program into a relief, toolpath, G-code and dry run,
    and stream the program to a machine after the operator's start. Prose and curl examples:
    docs/api.md. With an API token configured every operation except /api/health needs
    `Authorization: Bearer <token>`.
servers:
  - url: http://127.0.0.1:8080
security:
  - bearer: []
  - session: []
paths:
  /api/health:
    get:
      summary: Liveness
      security: []
      responses:
        "200":
          description: ok
          content:
            application/json:
              schema:
                type: object
                properties:
                  status: {type: string, example: ok}
                  version: {type: string}
                  uptime_seconds: {type: number}
                  machines: {type: integer}
                  live_jobs: {type: integer}
  /metrics:
    get:
      summary: Prometheus metrics (text format 0.0.4)
      responses:
        "200":
          description: metrics
          content:
            text/plain:
              schema: {type: string}
  /api/jobs:
    get:
      summary: List jobs, newest first
      parameters:
        - {name: state, in: query, schema: {$ref: "#/components/schemas/JobState"}}
        - {name: machine, in: query, schema: {type: string}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 50}}
        - {name: offset, in: query, schema: {type: integer, minimum: 0, default: 0}}
      responses:
        "200":
          description: jobs
          content:
            application/json:
              schema:
                type: object
                properties:
                  jobs: {type: array, items: {$ref: "#/components/schemas/Job"}}
                  limit: {type: integer}
                  offset: {type: integer}
        "422": {$ref: "#/components/responses/Error"}
    post:
      summary: Create a job
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              required: [file]
              properties:
                file: {type: string, format: binary, description: "PNG/JPEG/TIFF/BMP picture or G-code text"}
                spec: {type: string, description: "JSON: cam job spec (docs/job-spec.md) + machine, dry_run, name, input_kind, bas_relief"}
                machine: {type: string}
                name: {type: string}
                dry_run: {type: string, enum: ["true", "false"]}
                input_kind: {type: string, enum: [image, heightmap, gcode]}
          application/json:
            schema:
              type: object
              required: [upload_id]
              properties:
                upload_id: {type: string, pattern: "^[0-9a-f]{32}$"}
                spec: {type: object}
                machine: {type: string}
                name: {type: string}
                dry_run: {type: boolean}
                input_kind: {type: string, enum: [image, heightmap, gcode]}
      responses:
        "201":
          description: created
          headers:
            Location: {schema: {type: string}}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "400": {$ref: "#/components/responses/Error"}
        "413": {$ref: "#/components/responses/Error"}
        "415": {$ref: "#/components/responses/Error"}
        "422": {$ref: "#/components/responses/Error"}
        "429": {$ref: "#/components/responses/Error"}
  /api/uploads:
    post:
      summary: Store an input for a later JSON job request
      requestBody:
        required: true
        content:
          image/png: {schema: {type: string, format: binary}}
          image/jpeg: {schema: {type: string, format: binary}}
          image/tiff: {schema: {type: string, format: binary}}
          image/bmp: {schema: {type: string, format: binary}}
          text/x-gcode: {schema: {type: string}}
      parameters:
        - {name: kind, in: query, schema: {type: string, enum: [heightmap]}}
      responses:
        "201":
          description: stored
          content:
            application/json:
              schema:
                type: object
                properties:
                  upload_id: {type: string}
                  input_kind: {type: string}
                  bytes: {type: integer}
        "413": {$ref: "#/components/responses/Error"}
        "415": {$ref: "#/components/responses/Error"}
  /api/jobs/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer, minimum: 1}}
    get:
      summary: One job
      responses:
        "200":
          description: the job
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "404": {$ref: "#/components/responses/Error"}
    delete:
      summary: Delete a finished or waiting job and its artifacts
      responses:
        "204": {description: deleted}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /api/jobs/{id}/transitions:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer}}
    get:
      summary: Every committed state transition with its reason
      responses:
        "200":
          description: transitions
          content:
            application/json:
              schema:
                type: object
                properties:
                  transitions:
                    type: array
                    items:
                      type: object
                      properties:
                        from: {type: string, nullable: true}
                        to: {type: string}
                        at_ms: {type: integer}
                        reason: {type: string}
        "404": {$ref: "#/components/responses/Error"}
  /api/jobs/{id}/files/{name}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer}}
      - name: name
        in: path
        required: true
        schema:
          type: string
          enum: [relief.png, relief.stl, preview.png, program.nc, carved.png, error-map.png, report.json]
    get:
      summary: An artifact
      parameters:
        - {name: If-None-Match, in: header, schema: {type: string}}
      responses:
        "200":
          description: the file
          headers:
            ETag: {schema: {type: string}}
            Last-Modified: {schema: {type: string}}
          content:
            image/png: {schema: {type: string, format: binary}}
            model/stl: {schema: {type: string, format: binary}}
            text/x-gcode: {schema: {type: string}}
            application/json: {schema: {type: object}}
        "304": {description: not modified}
        "404": {$ref: "#/components/responses/Error"}
  /api/jobs/{id}/3d/{name}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer}}
      - {name: name, in: path, required: true, schema: {type: string, enum: [relief, carved, toolpath]}}
      - name: max
        in: query
        description: "grids: cells on the longer side, 16..1024 (default 256); toolpath: vertices, 1000..1000000 (default 100000)"
        schema: {type: integer}
    get:
      summary: 3D data for the web page (binary float32 grid "BGRD" or decimated toolpath "BTPH"; formats in api.md)
      parameters:
        - {name: If-None-Match, in: header, schema: {type: string}}
      responses:
        "200":
          description: the grid or the toolpath, little-endian
          headers:
            ETag: {schema: {type: string}}
          content:
            application/octet-stream: {schema: {type: string, format: binary}}
        "304": {description: not modified}
        "422": {$ref: "#/components/responses/Error"}
        "404": {$ref: "#/components/responses/Error"}
        "405": {$ref: "#/components/responses/Error"}
  /:
    get:
      summary: The web page (index.html); its files are under /web/{name}, from a fixed allow-list
      security: []
      responses:
        "200":
          description: the page
          content:
            text/html: {schema: {type: string}}
  /web/{name}:
    parameters:
      - {name: name, in: path, required: true, schema: {type: string}, description: "a file of the allow-list (server/CMakeLists.txt BASSO_WEB_FILES), e.g. app.js, vendor/three.module.min.js"}
    get:
      summary: A file of the web page (ETag = content hash)
      security: []
      responses:
        "200":
          description: the file
          content:
            text/javascript: {schema: {type: string}}
            text/css: {schema: {type: string}}
            application/json: {schema: {type: object}}
        "304": {description: not modified}
        "404": {$ref: "#/components/responses/Error"}
  /api/session:
    get:
      summary: Whether a login is needed and whether this request is authenticated
      security: []
      responses:
        "200":
          description: session state
          content:
            application/json:
              schema:
                type: object
                properties:
                  auth_required: {type: boolean}
                  authenticated: {type: boolean}
  /api/login:
    post:
      summary: Trade the API token for an HttpOnly, SameSite=Strict session cookie (basso_session)
      security: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [token]
              properties:
                token: {type: string}
      responses:
        "200":
          description: logged in
          headers:
            Set-Cookie: {schema: {type: string}, description: "basso_session=<64 hex>; Path=/; HttpOnly; SameSite=Strict; Max-Age=43200"}
          content:
            application/json:
              schema: {type: object, properties: {authenticated: {type: boolean}}}
        "422": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /api/logout:
    post:
      summary: Close the session and clear its cookie
      responses:
        "200":
          description: logged out
          headers:
            Set-Cookie: {schema: {type: string}}
  /api/jobs/{id}/{action}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer}}
      - {name: action, in: path, required: true, schema: {type: string, enum: [start, pause, resume, cancel, retry]}}
    post:
      summary: Operator action (start, pause = feed hold, resume = cycle start, cancel, retry)
      requestBody:
        required: false
        content:
          application/json:
            schema:
              type: object
              properties:
                from_line: {type: integer, minimum: 1, description: "retry only: program.nc line to resume at"}
      responses:
        "200":
          description: "the job after the action; on several nodes, when another node owns the machine, with command: {id, node, state: done} (docs/scale-out.md)"
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "202":
          description: "several nodes: the owning node took the command but has not answered within store.command_wait_ms; the job as it is now, command.state running"
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
        "422": {$ref: "#/components/responses/Error"}
        "504":
          description: "several nodes: the owning node never took the command up (it is expired, never carried out later)"
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ErrorBody"}
  /api/machines:
    get:
      summary: "Configured machines with their link state and owning node; on several nodes also the other nodes' machines (link: remote)"
      responses:
        "200":
          description: machines
          content:
            application/json:
              schema:
                type: object
                properties:
                  machines: {type: array, items: {$ref: "#/components/schemas/Machine"}}
  /api/machines/{name}:
    parameters:
      - {name: name, in: path, required: true, schema: {type: string}}
    get:
      summary: One machine
      responses:
        "200":
          description: the machine
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Machine"}
        "404": {$ref: "#/components/responses/Error"}
  /api/machines/{name}/override:
    parameters:
      - {name: name, in: path, required: true, schema: {type: string}}
    post:
      summary: GRBL real-time feed / rapid override for the job streaming on the machine
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - {type: object, required: [feed], properties: {feed: {type: string, enum: ["+10", "-10", "100"]}}}
                - {type: object, required: [rapid], properties: {rapid: {type: integer, enum: [100, 50, 25]}}}
      responses:
        "202":
          description: sent; overrides_percent shows it with the next status reports
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Machine"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
        "422": {$ref: "#/components/responses/Error"}
  /api/events:
    get:
      summary: "Server-Sent Events (event types job, progress, machine); id: increases, the same on every node of a shared store"
      parameters:
        - {name: Last-Event-ID, in: header, required: false, schema: {type: string}, description: "resume: the events after this id are sent first, once (docs/api.md)"}
      responses:
        "200":
          description: an endless event stream
          content:
            text/event-stream:
              schema: {type: string}
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer}
    session: {type: apiKey, in: cookie, name: basso_session, description: "set by POST /api/login; state-changing requests must also pass the Origin check (403)"}
  responses:
    Error:
      description: an error
      content:
        application/json:
          schema: {$ref: "#/components/schemas/ErrorBody"}
  schemas:
    JobState:
      type: string
      enum: [queued, generating, ready, waiting, streaming, paused, done, failed, cancelled, interrupted]
    Error:
      type: object
      required: [code, message]
      properties:
        code: {type: string, description: "stable code, docs/errors.md"}
        message: {type: string}
        field: {type: string, description: "JSON path of the offending field"}
        file: {type: string}
        line: {type: integer}
        column: {type: integer}
    ErrorBody:
      type: object
      properties:
        error: {$ref: "#/components/schemas/Error"}
    Job:
      type: object
      properties:
        id: {type: integer}
        name: {type: string}
        machine: {type: string, nullable: true}
        state: {$ref: "#/components/schemas/JobState"}
        input_kind: {type: string, enum: [image, heightmap, gcode]}
        dry_run: {type: boolean}
        start_requested: {type: boolean}
        created_at: {type: string, format: date-time}
        updated_at: {type: string, format: date-time}
        started_at: {type: string, format: date-time, nullable: true}
        finished_at: {type: string, format: date-time, nullable: true}
        progress_percent: {type: number}
        lines_total: {type: integer}
        lines_sent: {type: integer}
        lines_acked: {type: integer}
        last_acked_line: {type: integer}
        resume_from_line: {type: integer}
        estimated_seconds: {type: number, nullable: true}
        eta_seconds: {type: number, nullable: true}
        machine_state: {type: string}
        stage_timings: {type: object, additionalProperties: {type: number}}
        warnings: {type: array, items: {type: string}}
        error:
          allOf: [{$ref: "#/components/schemas/Error"}]
          nullable: true
        links: {type: object}
    Machine:
      type: object
      properties:
        name: {type: string}
        transport:
          type: object
          properties:
            kind: {type: string, enum: [sim, serial, tcp, modbus-tcp, modbus-rtu]}
            device: {type: string}
            baud: {type: integer}
            host: {type: string}
            port: {type: integer}
            sim_speedup: {type: number}
            unit_id: {type: integer, description: "modbus-tcp / modbus-rtu unit id"}
            faults: {type: array, items: {type: string}, description: "sim fault specs (error@K:N, ...)"}
        dialect: {type: string, enum: [grbl, linuxcnc]}
        time_profile: {type: string, nullable: true}
        travel_mm: {type: object}
        safe_z_mm: {type: number}
        auto_start: {type: boolean}
        current_job: {type: integer, nullable: true}
        link: {type: string, enum: [idle, connected, streaming, error]}
        controller_state: {type: string, nullable: true}
        position_mm: {$ref: "#/components/schemas/Xyz"}
        machine_position_mm:
          allOf: [{$ref: "#/components/schemas/Xyz"}]
          nullable: true
        work_position_mm:
          allOf: [{$ref: "#/components/schemas/Xyz"}]
          nullable: true
        feed_mm_per_min: {type: number, nullable: true}
        spindle_rpm: {type: number, nullable: true}
        overrides_percent:
          type: object
          nullable: true
          properties:
            feed: {type: integer}
            rapid: {type: integer}
            spindle: {type: integer}
        last_error: {type: string}
    Xyz:
      type: object
      properties:
        x: {type: number}
        y: {type: number}
        z: {type: number}
