openapi: 3.1.0
info:
  title: cleanmap
  version: 0.1.0
  description: |
    Spatio-temporal environment map of a cleaning site: where and when people are, where dirt
    appears, and when and where to clean. Positions are map-frame metres (x right, y up); times are
    RFC 3339 (Unix seconds are accepted in bodies); time slots are site-local (`mon-00` .. `sun-23`
    for hourly slots). Errors are RFC 9457 `application/problem+json`.
servers:
  - url: http://127.0.0.1:8080
security:
  - bearer: []
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: "`cleanmap token create --role robot|operator|viewer --name NAME`"
  parameters:
    site: {name: site, in: path, required: true, schema: {type: string}}
    mission: {name: mission, in: path, required: true, schema: {type: string}}
    layer:
      name: layer
      in: path
      required: true
      schema:
        type: string
        enum: [passes, person_seconds, observed_seconds, presence, dirt, dirt_observed, dirt_dirty, dirt_score]
    slot: {name: slot, in: query, description: "slot label (e.g. mon-08) or now; one of slot, mission or at", schema: {type: string}}
    missionQuery: {name: mission, in: query, description: "a mission id; one of slot, mission or at", schema: {type: string}}
    at: {name: at, in: query, description: "presence only; an instant (RFC 3339 or Unix seconds) to predict the expected people per cell for; one of slot, mission or at", schema: {type: string}}
    cellModel: {name: model, in: query, description: "with at; histogram (the slot's observations), fremen (each cell's spectral model) or best (default; per cell whichever predicted its held-out missions better, FreMEn where the slot was never observed)", schema: {type: string, enum: [histogram, fremen, best]}}
  schemas:
    LaserScan:
      type: object
      required: [angle_min, angle_increment, range_min, range_max, ranges]
      properties:
        angle_min: {type: number}
        angle_increment: {type: number, exclusiveMinimum: 0}
        range_min: {type: number, minimum: 0}
        range_max: {type: number}
        ranges:
          type: array
          maxItems: 100000
          items: {oneOf: [{type: number}, {type: "null"}]}
    Problem:
      type: object
      properties:
        type: {type: string}
        title: {type: string}
        status: {type: integer}
        detail: {type: string}
        instance: {type: string}
    Instant:
      oneOf:
        - {type: string, format: date-time}
        - {type: number, description: Unix seconds}
    Site:
      type: object
      required: [id, timezone]
      properties:
        id: {type: string, pattern: "^[A-Za-z0-9._-]{1,64}$"}
        name: {type: string}
        timezone: {type: string, description: IANA time zone, e.g. Europe/Rome}
        cell_size: {type: number, default: 0.2, description: metres}
        slot_minutes: {type: integer, default: 60}
        slot_count: {type: integer, readOnly: true}
        data_version: {type: integer, readOnly: true}
    Mission:
      type: object
      properties:
        id: {type: string}
        site: {type: string}
        robot: {type: string}
        start: {$ref: "#/components/schemas/Instant"}
        end: {$ref: "#/components/schemas/Instant"}
        ended: {type: boolean}
        poses: {type: integer}
        tracks: {type: integer}
        track_points: {type: integer}
        dirt_observations: {type: integer}
    Pose:
      type: object
      required: [t, x, y, yaw]
      properties:
        t: {$ref: "#/components/schemas/Instant"}
        x: {type: number}
        y: {type: number}
        yaw: {type: number, description: radians, counter-clockwise from +x}
    Track:
      type: object
      required: [track_id, points]
      properties:
        track_id: {oneOf: [{type: string}, {type: integer}]}
        points:
          type: array
          items:
            type: object
            required: [t, x, y]
            properties:
              t: {$ref: "#/components/schemas/Instant"}
              x: {type: number}
              y: {type: number}
    DirtObservation:
      type: object
      required: [t, x, y, score, dirty]
      properties:
        t: {$ref: "#/components/schemas/Instant"}
        x: {type: number}
        y: {type: number}
        score: {type: number}
        dirty: {type: boolean}
        samples:
          type: integer
          minimum: 1
          maximum: 16777216
          default: 1
          description: >-
            How many of the cell's pixels the frame judged: the observation's weight in its
            pass's median (a near view of the whole cell outweighs a far one of its edge).
    Zone:
      type: object
      required: [name, polygon]
      properties:
        name: {type: string}
        polygon:
          type: array
          minItems: 3
          items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
    Accepted:
      type: object
      properties:
        mission: {type: string}
        accepted: {type: integer}
  responses:
    Problem:
      description: the request could not be served; see detail
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
paths:
  /healthz:
    get:
      summary: liveness
      security: []
      responses:
        "200": {description: the process is serving}
  /readyz:
    get:
      summary: readiness (database open and writable)
      security: []
      responses:
        "200": {description: ready}
        "503": {$ref: "#/components/responses/Problem"}
  /metrics:
    get:
      summary: Prometheus metrics (requests by route and status, latency histogram, ingest counters)
      responses:
        "200":
          description: text exposition format
          content:
            text/plain: {}
  /api/v1/openapi.yaml:
    get:
      summary: this document
      security: []
      responses:
        "200":
          description: OpenAPI 3.1
          content:
            application/yaml: {}
  /api/v1/sites:
    get:
      summary: list sites (viewer, operator, robot)
      responses:
        "200":
          description: sites
          content:
            application/json:
              schema:
                type: object
                properties:
                  sites: {type: array, items: {$ref: "#/components/schemas/Site"}}
        "401": {$ref: "#/components/responses/Problem"}
    post:
      summary: create a site (operator)
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/Site"}
      responses:
        "201":
          description: created
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Site"}
        "400": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}:
    get:
      summary: one site
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: the site
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Site"}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/missions:
    get:
      summary: the site's missions
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: missions, oldest first
          content:
            application/json:
              schema:
                type: object
                properties:
                  missions: {type: array, items: {$ref: "#/components/schemas/Mission"}}
    post:
      summary: start a mission (robot); idempotent for a given id
      parameters: [{$ref: "#/components/parameters/site"}]
      requestBody:
        content:
          application/json:
            schema:
              type: object
              properties:
                id: {type: string, description: optional; generated when absent}
                robot: {type: string}
                start: {$ref: "#/components/schemas/Instant"}
      responses:
        "201":
          description: created
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
        "200": {description: the mission existed}
        "409": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}:
    get:
      summary: a mission and what it holds
      parameters: [{$ref: "#/components/parameters/mission"}]
      responses:
        "200":
          description: the mission
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/poses:
    post:
      summary: add robot poses (robot); acknowledged once committed, duplicates ignored
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {type: array, items: {$ref: "#/components/schemas/Pose"}}
      responses:
        "200":
          description: committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Accepted"}
        "400": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/tracks:
    post:
      summary: add people trajectories in the map frame (robot); points merge by track and time
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {type: array, items: {$ref: "#/components/schemas/Track"}}
      responses:
        "200": {description: committed}
        "400": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/dirt:
    post:
      summary: add dirt observations, one per cell per frame (robot)
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {type: array, items: {$ref: "#/components/schemas/DirtObservation"}}
      responses:
        "200": {description: committed}
        "400": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/end:
    post:
      summary: end the mission (robot); its data enters the slot layers
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        content:
          application/json:
            schema:
              type: object
              properties:
                end: {$ref: "#/components/schemas/Instant"}
      responses:
        "200":
          description: ended
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
  /api/v1/sites/{site}/layers/{layer}:
    get:
      summary: a layer as a grid of values (null = unknown)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/layer"}
        - {$ref: "#/components/parameters/slot"}
        - {$ref: "#/components/parameters/missionQuery"}
        - {$ref: "#/components/parameters/at"}
        - {$ref: "#/components/parameters/cellModel"}
        - {name: bbox, in: query, description: "xmin,ymin,xmax,ymax in metres", schema: {type: string}}
      responses:
        "200":
          description: cell_size, origin, width, height, frame, slot or mission, values (rows south to north)
        "400": {$ref: "#/components/responses/Problem"}
        "422": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/heatmaps/{layer}.png:
    get:
      summary: a layer as a PNG (viridis, unknown transparent, +y up); metadata in X-Cleanmap-* headers
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/layer"}
        - {$ref: "#/components/parameters/slot"}
        - {$ref: "#/components/parameters/missionQuery"}
        - {$ref: "#/components/parameters/at"}
        - {$ref: "#/components/parameters/cellModel"}
        - {name: scale, in: query, description: pixels per cell (1-32), schema: {type: integer}}
        - {name: min, in: query, schema: {type: number}}
        - {name: max, in: query, schema: {type: number}}
        - {name: If-None-Match, in: header, schema: {type: string}}
      responses:
        "200":
          description: the image; ETag for revalidation
          content:
            image/png: {}
        "304": {description: unchanged since the ETag}
  /api/v1/sites/{site}/heatmaps/{layer}.json:
    get:
      summary: the metadata of the same heatmap (origin, cell size, size, value range, colormap)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/layer"}
        - {$ref: "#/components/parameters/slot"}
        - {$ref: "#/components/parameters/missionQuery"}
        - {$ref: "#/components/parameters/at"}
        - {$ref: "#/components/parameters/cellModel"}
      responses:
        "200": {description: metadata}
  /api/v1/sites/{site}/zones:
    get:
      summary: the site's zones
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: zones
          content:
            application/json:
              schema:
                type: object
                properties:
                  zones: {type: array, items: {$ref: "#/components/schemas/Zone"}}
    post:
      summary: create or replace a zone (operator)
      parameters: [{$ref: "#/components/parameters/site"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/Zone"}
      responses:
        "201": {description: created}
        "200": {description: replaced}
        "400": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/zones/{zone}:
    delete:
      summary: delete a zone (operator)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: zone, in: path, required: true, schema: {type: string}}
      responses:
        "204": {description: deleted}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/when-to-clean:
    get:
      summary: candidate start times for cleaning a zone, fewest expected people first
      description: >-
        People are predicted by the zone's best presence model (`model`): the slot histogram,
        FreMEn or the static mean, whichever predicted the zone's latest quarter of samples best
        from the earlier ones (`model_scores`); the histogram unless another is clearly better.
        `confidence` shrinks where the zone was observed little.
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: zone, in: query, required: true, schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601, default PT1H", schema: {type: string}}
        - {name: from, in: query, description: "RFC 3339, default now", schema: {type: string}}
        - {name: to, in: query, description: "RFC 3339, default from + 24 h", schema: {type: string}}
        - {name: step, in: query, description: "ISO 8601, default PT15M", schema: {type: string}}
        - {name: limit, in: query, schema: {type: integer, default: 10}}
      responses:
        "200":
          description: >-
            candidates with start, end, slots, expected_people, expected_person_seconds,
            observed_fraction, observed_seconds_per_cell, assumed_seconds (no observation of that
            slot), pooled_seconds (of those, figured from the same hour on other days), has_data,
            confidence
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/where-to-clean:
    get:
      summary: zones ranked by expected dirt and few expected people, each with its reason
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: at, in: query, description: "RFC 3339, default now", schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601, default PT1H", schema: {type: string}}
      responses:
        "200":
          description: >-
            zones with score, dirty_fraction, expected_dirty_m2, expected_people, model (the
            presence model that predicted the people: histogram, fremen or static), method (wet or
            dry: wet only where at most the site's `cleaning.wet_max_people` are expected) and
            reason
  /api/v1/sites/{site}/schedule:
    get:
      summary: a day's cleaning plan for one robot, a window per zone (JSON or iCalendar)
      description: >-
        Each zone gets one window of `duration` inside the site's cleaning hours and outside its
        excluded periods (config `cleaning`), where its presence model expects the fewest people;
        windows do not overlap; zones are placed by regret (the one that loses most if pushed off
        its best window first). `format=ics` or `Accept: text/calendar` answers RFC 5545
        iCalendar with one VEVENT per window (UTC times, stable UIDs per site, day and zone).
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: date, in: query, required: true, description: "the site's local day, YYYY-MM-DD", schema: {type: string}}
        - {name: zones, in: query, description: "comma-separated zone names; default every zone", schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601 per zone, default PT30M", schema: {type: string}}
        - {name: step, in: query, description: "ISO 8601, default PT15M", schema: {type: string}}
        - {name: format, in: query, schema: {type: string, enum: [json, ics]}}
      responses:
        "200":
          description: windows (zone, start, end, expected_people, confidence, model), unscheduled zones
          content:
            application/json: {}
            text/calendar: {}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/report.json:
    get:
      summary: what the mission did and found
      description: >-
        Duration, path length, the area the cleaning deck (0.7 m) swept and what each zone
        missed, dirt spots (4-connected dirty cells of the mission's median dirt layer:
        centroid, area, mean score), floor objects met (sightings within 0.3 m merged), people
        met (trajectories) and the closest any came to the robot, and the site's figures over
        the 30 days up to the mission's end.
      parameters:
        - {$ref: "#/components/parameters/mission"}
      responses:
        "200": {description: the report}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/report.html:
    get:
      summary: the mission report as one self-contained page (images embedded, prints well)
      parameters:
        - {$ref: "#/components/parameters/mission"}
      responses:
        "200":
          description: HTML with the coverage map, dirt spots, zones, floor objects, people and the site's 30 days
          content:
            text/html: {}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/perception/lidar:
    post:
      summary: detect people in one lidar cloud (robot); stateless, nothing is stored
      description: >-
        The FLOBOT 3D-lidar detector: z pass-through, ring clustering, human-size volume filter,
        71 features, the shipped SVM, probability threshold 0.7. Results are in the sensor frame.
      parameters:
        - {name: candidates, in: query, description: "true: every cluster that passed the volume filter, with features", schema: {type: boolean}}
      requestBody:
        required: true
        content:
          application/octet-stream:
            schema: {type: string, format: binary, description: "float32 x, y, z, intensity records, little-endian"}
          application/x-pcd:
            schema: {type: string, format: binary, description: "a PCD file (ascii, binary or binary_compressed)"}
      responses:
        "200": {description: "detections: centroid, box, probability, person, points"}
        "400": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/frames/lidar:
    post:
      summary: a lidar frame of the mission (robot); detected people are stored in the map frame
      description: >-
        The frame's time and the robot pose at that time come as query parameters; the lidar
        extrinsics are the server's configuration. The pose is stored with the mission's poses.
      parameters:
        - {$ref: "#/components/parameters/mission"}
        - {name: t, in: query, required: true, schema: {type: string, format: date-time}}
        - {name: x, in: query, required: true, schema: {type: number}}
        - {name: y, in: query, required: true, schema: {type: number}}
        - {name: yaw, in: query, required: true, schema: {type: number}}
      requestBody:
        required: true
        content:
          application/octet-stream:
            schema: {type: string, format: binary}
          application/x-pcd:
            schema: {type: string, format: binary}
      responses:
        "200": {description: "the detections in the map frame, committed"}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/detections:
    post:
      summary: people detections of one configured detector (robot), on to the mission's tracker
      description: >-
        Each detection is either a position in the map frame (x, y) or a range and bearing
        (metres, radians counter-clockwise from the sensor's heading) with the sensor's pose in
        the map frame; detections of one detector at one time form one frame. Detectors and their
        observation models are the server's `tracker` configuration (default lidar, legs,
        upper_body); legs measures range and bearing, so its detections need `sensor`. Frames
        may arrive out of order: they wait `tracker.reorder_window_s` to be put in time order.
        Committed before the answer; when the mission ends, the tracker's trajectories of all
        its stored detections go into its tracks and the human layers.
      parameters:
        - {$ref: "#/components/parameters/mission"}
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [detector, detections]
              properties:
                detector: {type: string}
                detections:
                  type: array
                  items:
                    type: object
                    required: [t]
                    properties:
                      t: {$ref: "#/components/schemas/Instant"}
                      x: {type: number}
                      y: {type: number}
                      range: {type: number, minimum: 0}
                      bearing: {type: number}
                      sensor:
                        type: object
                        required: [x, y, yaw]
                        properties: {x: {type: number}, y: {type: number}, yaw: {type: number}}
                      z: {type: number}
                      probability: {type: number, minimum: 0, maximum: 1}
      responses:
        "200": {description: "the detections, committed"}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/tracks/live:
    get:
      summary: the people the mission's tracker follows right now
      description: >-
        Each track's state in the map frame (x, y in m, vx, vy in m/s), its 4x4 covariance in the
        order x, vx, y, vy, the time of its last update and how many detections it has taken.
        `t` is the tracker's clock (the newest frame it applied); `waiting_frames` are in the
        reorder buffer. An ended mission has no live tracks.
      parameters:
        - {$ref: "#/components/parameters/mission"}
      responses:
        "200": {description: the live tracks}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/models/lidar:
    get:
      summary: the lidar person classifier versions, the active one, and online learning's state
      description: >-
        Version 0 is the model shipped in data/; higher versions were trained online and stored
        in the database with their held-back F1 and whether they were accepted.
      responses:
        "200": {description: versions and learning status}
  /api/v1/models/lidar/active:
    post:
      summary: switch the active lidar classifier (operator)
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [version]
              properties:
                version: {type: integer, minimum: 0}
      responses:
        "200": {description: versions and learning status after the switch}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
  /api/v1/perception/floor:
    post:
      summary: one floor RGB-D frame through the floor pipeline, answered in the camera frame (robot)
      description: >-
        multipart/form-data with `color` (PNG, 8-bit), `depth` (PNG, 16-bit single channel,
        millimetres, registered to colour, same size), optional `ignore` (PNG mask of pixels to
        leave out) and optional `metadata` (JSON; `intrinsics` {fx, fy, cx, cy} overrides the
        configured camera). Answers the floor surface (plane and quadratic correction), the
        objects standing on it (position, footprint, height) and the dirty blocks.
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              required: [color, depth]
              properties:
                color: {type: string, format: binary}
                depth: {type: string, format: binary}
                ignore: {type: string, format: binary}
                metadata: {type: string}
      responses:
        "200": {description: floor, objects and dirt of the frame}
        "400": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/frames/floor:
    post:
      summary: a floor RGB-D frame of the mission (robot); dirt per map cell and floor objects are stored
      description: >-
        As /perception/floor, with `metadata` required: `t` (RFC 3339 or Unix seconds) and `pose`
        {x, y, yaw}, the robot pose in the map frame. Floor pixels are projected through the floor
        surface into the site's cells; each cell seen gets one observation (dirty or clean) per
        frame, and when the mission ends the temporal median of those observations is its dirt
        layer. The pose, the observations and the floor objects are committed together.
      parameters:
        - {$ref: "#/components/parameters/mission"}
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              type: object
              required: [color, depth, metadata]
              properties:
                color: {type: string, format: binary}
                depth: {type: string, format: binary}
                ignore: {type: string, format: binary}
                metadata: {type: string}
      responses:
        "200": {description: "what the frame saw, committed"}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
  /api/v1/perception/scan2d:
    post:
      summary: one 2D laser scan through the leg detector, answered in the laser frame (robot)
      description: >-
        JSON {angle_min, angle_increment (rad, > 0), range_min, range_max (m), ranges: [m or
        null for no return]}; beam k points at angle_min + k * angle_increment, counter-clockwise
        from the laser's x axis. Segments of the scan are classified as legs by a random forest;
        two legs closer than 0.6 m are one person at their midpoint, a lone confident leg is a
        person whose other leg is hidden.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/LaserScan"}
      responses:
        "200": {description: "people: x, y (laser frame, m), legs (1 or 2), probability"}
        "400": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
  /api/v1/missions/{mission}/frames/scan2d:
    post:
      summary: a 2D laser scan of the mission (robot); people from legs become "legs" detections
      description: >-
        As /perception/scan2d, plus `t` (RFC 3339 or Unix seconds) and `pose` {x, y, yaw}, the
        robot pose in the map frame; the laser's mount in the robot frame is configured (`legs`
        section). The people are committed as detections of the "legs" detector with the laser's
        map pose (the tracker's polar model), the pose as a robot pose, and they feed the
        mission's live tracker.
      parameters:
        - {$ref: "#/components/parameters/mission"}
      requestBody:
        required: true
        content:
          application/json:
            schema:
              allOf:
                - {$ref: "#/components/schemas/LaserScan"}
                - type: object
                  required: [t, pose]
                  properties:
                    t: {oneOf: [{type: string}, {type: number}]}
                    pose:
                      type: object
                      properties: {x: {type: number}, y: {type: number}, yaw: {type: number}}
      responses:
        "200": {description: "people in the map frame, committed"}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/static-map.png:
    get:
      summary: the site's static map (OctoMap projected to the site's cells), +y up
      description: >-
        Occupied cells black, free white, unknown transparent; one pixel per cell, the bottom-left
        pixel is the cell at the origin given by static-map.json. Built from the lidar frames of
        replayed missions.
      parameters:
        - {$ref: "#/components/parameters/site"}
      responses:
        "200":
          description: PNG
          content:
            image/png:
              schema: {type: string, format: binary}
        "404": {$ref: "#/components/responses/Problem"}
  /api/v1/sites/{site}/static-map.json:
    get:
      summary: the static map's frame, cell size, origin (m) and size
      parameters:
        - {$ref: "#/components/parameters/site"}
      responses:
        "200": {description: metadata}
        "404": {$ref: "#/components/responses/Problem"}
