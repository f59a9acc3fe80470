openapi: 3.0.3
info:
  title: graspcell serve
  version: "1"
  description: >
    The graspcell planner as a workcell service (docs/serve.md). Every answer
    is JSON; every error answer is an Error. With --token-file, every request
    needs `Authorization: Bearer TOKEN` (401 otherwise).
servers:
  - url: http://127.0.0.1:8470
paths:
  /v1/health:
    get:
      summary: Liveness and load
      responses:
        "200":
          description: Serving
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Health"}
        "401": {$ref: "#/components/responses/Unauthorised"}
  /v1/version:
    get:
      summary: Versions of graspcell, the API and the HTTP library
      responses:
        "200":
          description: Versions
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Version"}
        "401": {$ref: "#/components/responses/Unauthorised"}
  /v1/grippers:
    get:
      summary: The grippers this server plans for
      responses:
        "200":
          description: Grippers, in load order
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Grippers"}
        "401": {$ref: "#/components/responses/Unauthorised"}
  /v1/plan:
    post:
      summary: Ranked grasps for a rectified stereo pair or a point cloud
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              description: "Either left, right and camera (a stereo pair), or cloud"
              properties:
                left:
                  type: string
                  format: binary
                  description: Left (reference) image, PNG, 8-bit grey, BGR or BGRA
                right:
                  type: string
                  format: binary
                  description: Right image, PNG, the left's size
                camera:
                  type: string
                  format: binary
                  description: >
                    OpenCV FileStorage camera file as `graspcell render` writes
                    camera.yaml (image_width, image_height, camera_matrix,
                    baseline, T_world_left)
                cloud:
                  type: string
                  format: binary
                  description: "A point cloud instead of the pair: PLY or PCD (the file's name ends .ply or .pcd), world frame, z up, platform top at z = 0, as `graspcell plan --cloud` reads"
                weights:
                  type: string
                  format: binary
                  description: "Criteria weights file (default: the server's --weights)"
                grippers:
                  type: string
                  description: "Comma-separated gripper names (default: every gripper the server loaded)"
                top_k:
                  type: integer
                  minimum: 1
                  maximum: 1000
                  default: 5
                  description: Ranked grasps to return
      responses:
        "200":
          description: The plan
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Plan"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorised"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "429":
          description: Every place is taken (workers + queue); retry after Retry-After seconds
          headers:
            Retry-After:
              schema: {type: integer}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "504":
          description: Not answered within the deadline (--deadline); its work is cancelled at the loop's next cancellation point
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
  /v1/execute:
    post:
      summary: Lift trials of given grasps in a scene, as `graspcell execute --grasps` runs them
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              required: [scene, grasps]
              properties:
                scene:
                  type: string
                  format: binary
                  description: "A scene file (docs/formats.md): its relative paths resolve as if it lay in the server's scenes/ folder, and its trials use the server's grippers. With `experiment`: a scene id of that experiment (a scene file's stem, or gen-NNNNNN for a generated scene) or its 0-based index in experiment order, resolved as `graspcell experiment` resolves it"
                experiment:
                  type: string
                  pattern: "^[^/].*\\.yaml$"
                  description: "An experiment file of the server's scenes/experiments/ folder, relative to it, without `..` (e.g. smoke.yaml): then `scene` names one of its scenes"
                grasps:
                  type: string
                  format: binary
                  description: "grasps.json (named *.json) or another planner's CSV (named *.csv), docs/physics.md \"Batch execution\""
                top:
                  type: integer
                  minimum: 1
                  maximum: 1000
                  description: "Only the first K grasps (grasps.json: the K best)"
      responses:
        "200":
          description: One trial per grasp, in the file's order
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Execute"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorised"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "429":
          description: Every place is taken (workers + queue); retry after Retry-After seconds
          headers:
            Retry-After:
              schema: {type: integer}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "504":
          description: Not answered within the deadline (--deadline); its work is cancelled at the loop's next cancellation point
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
components:
  responses:
    BadRequest:
      description: "Malformed body or bad file; `error` is the command line's FILE:LINE: KEY: message text"
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    Unauthorised:
      description: Missing or wrong bearer token
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    TooLarge:
      description: Body over the byte limit, or an image over the pixel limit
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
  schemas:
    Error:
      type: object
      required: [error, field, line]
      properties:
        error: {type: string, description: "FILE:LINE: KEY: message (parts omitted when unknown)"}
        field: {type: string, nullable: true, description: "The form field or file key at fault"}
        line: {type: integer, nullable: true, description: "1-based line in the file, when known"}
    Health:
      type: object
      required: [status, workers, capacity, admitted, running]
      properties:
        status: {type: string, enum: [ok, stopping]}
        workers: {type: integer, description: "Worker threads"}
        capacity: {type: integer, description: "Requests admitted at most (workers + queue)"}
        admitted: {type: integer, description: "Requests admitted now (reading, waiting or running)"}
        running: {type: integer, description: "Plans running now"}
    Version:
      type: object
      required: [graspcell, revision, api, cpp_httplib]
      properties:
        graspcell: {type: string}
        revision: {type: string, description: "git revision built from (12 hex digits, -dirty if edited) or unknown"}
        api: {type: string, enum: [v1]}
        cpp_httplib: {type: string}
    Grippers:
      type: object
      required: [grippers]
      properties:
        grippers:
          type: array
          items:
            type: object
            required: [name, opening_min, opening_max, finger_width, finger_thickness, finger_length, finger_force]
            properties:
              name: {type: string}
              opening_min: {type: number, description: "m"}
              opening_max: {type: number, description: "m"}
              finger_width: {type: number, description: "m, along x_G"}
              finger_thickness: {type: number, description: "m, along y_G"}
              finger_length: {type: number, description: "m, along z_G"}
              finger_force: {type: number, description: "N per finger"}
    Pose:
      type: object
      description: X_WG, the gripper frame G in the world frame W (z up, platform top at z = 0)
      required: [position, orientation]
      properties:
        position: {type: array, items: {type: number}, minItems: 3, maxItems: 3, description: "m, [x, y, z]"}
        orientation: {type: array, items: {type: number}, minItems: 4, maxItems: 4, description: "unit quaternion [x, y, z, w]"}
    Grasp:
      type: object
      description: A candidate as grasps.json writes it (docs/outputs.md), with its rank
      required: [rank, id, gripper, kind, object, extrusion, segment, pose, opening, criteria, normalised, score, bound, eliminated]
      properties:
        rank: {type: integer, description: "1 = best"}
        id: {type: integer, description: "Candidate id in the plan"}
        gripper: {type: string}
        kind: {type: string, enum: [top, side]}
        object: {type: integer}
        extrusion: {type: integer}
        segment: {type: integer}
        pose: {$ref: "#/components/schemas/Pose"}
        opening: {type: number, description: "m, before closing"}
        criteria: {type: object, description: "The seven criteria, raw (docs/criteria.md)"}
        normalised: {type: object, description: "Each criterion in [0, 1], 1 best"}
        score: {type: number, description: "Weighted score"}
        bound: {type: boolean}
        eliminated: {type: string, nullable: true, description: "Always null here (ranked grasps are accepted ones)"}
    Plan:
      type: object
      required: [frame, grippers, grasps, best, candidates, accepted, model, timing_ms]
      properties:
        frame: {type: string, enum: [world]}
        grippers: {type: array, items: {type: string}}
        grasps: {type: array, items: {$ref: "#/components/schemas/Grasp"}}
        best: {type: integer, nullable: true, description: "The best candidate's id (null: no grasp)"}
        candidates: {type: integer}
        accepted: {type: integer}
        model:
          type: object
          required: [objects, extrusions, surfaces]
          properties:
            points: {type: integer, description: "Points of a given cloud (cloud requests only)"}
            objects: {type: integer}
            extrusions: {type: integer}
            surfaces: {type: array, items: {type: integer}}
        timing_ms:
          type: object
          description: Wall time of each stage that ran (stereo, model, plan), ms
          properties:
            stereo: {type: number}
            model: {type: number}
            plan: {type: number}
    Trial:
      type: object
      description: A row of trials.jsonl (docs/outputs.md), without wall times
      required: [index, gripper, pose, width, success, failure]
      properties:
        index: {type: integer, description: "0-based, in the grasps file's order"}
        gripper: {type: string}
        pose: {$ref: "#/components/schemas/Pose"}
        width: {type: number, description: "m, the opening before closing"}
        candidate: {type: integer, description: "Its id in a grasps.json"}
        success: {type: boolean}
        failure: {type: string, nullable: true, description: "null or the reason (docs/outputs.md, trial.json)"}
        verdict: {type: object, description: "The robust verdict, when the protocol judges robustly"}
    Execute:
      type: object
      required: [trials, lifted, timing_ms]
      properties:
        trials: {type: array, items: {$ref: "#/components/schemas/Trial"}}
        lifted: {type: integer, description: "Trials whose nominal lift succeeded"}
        timing_ms:
          type: object
          required: [settle, execute]
          properties:
            settle: {type: number}
            execute: {type: number}
