openapi: 3.1.0
info:
  title: cleanmap
  version: 0.1.0
  description: |
    Spatio-temporal environment map of a cleaning site: where and when people are, where dirt
    appears, and when and where to clean. Positions are map-frame metres (x right, y up); times are
    RFC 3339 (Unix seconds are accepted in bodies); time slots are site-local (`mon-00` .. `sun-23`
    for hourly slots). Errors are RFC 9457 `application/problem+json`; each `type` is one of the
    URIs listed under the Problem schema, and GET on it describes it.

    Tokens come from the server's operator: `cleanmap token create --db DB --role
    robot|operator|viewer --name NAME` prints one once. Viewers read, operators also manage sites,
    zones and models, robots write mission data.
servers:
  - url: http://127.0.0.1:8080
security:
  - bearer: []
tags:
  - {name: service, description: "health, metrics and this document"}
  - {name: sites, description: "sites, missions and zones"}
  - {name: ingest, description: "what a robot reports during a mission"}
  - {name: maps, description: "the people and dirt layers, heatmaps and the static map"}
  - {name: planning, description: "when and where to clean, schedules"}
  - {name: reports, description: "mission reports"}
  - {name: perception, description: "stateless detectors and models"}
  - {name: privacy, description: "what is kept of what the robots see, and the floor images a site keeps"}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: "`cleanmap token create --db DB --role robot|operator|viewer --name NAME`"
  parameters:
    site: {name: site, in: path, required: true, schema: {type: string}}
    mission: {name: mission, in: path, required: true, schema: {type: string}}
    floorImage: {name: image, in: path, required: true, description: a kept floor image's id, schema: {type: integer, minimum: 0}}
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
    colormap:
      name: colormap
      in: query
      description: "viridis (default for people layers) or ylorbr (yellow-orange-brown; default for dirt layers)"
      schema: {type: string, enum: [viridis, ylorbr]}
    range:
      name: range
      in: query
      description: >-
        selection (default): the colour scale spans this selection's values (0 to their 99th
        percentile); week: with slot, it spans the widest of those over the site's whole week,
        so one colour means one value at every hour
      schema: {type: string, enum: [selection, week], default: selection}
  headers:
    WWW-Authenticate:
      description: '`Bearer realm="cleanmap"`, with `error="invalid_token"` when a token was sent but is unknown or revoked'
      schema: {type: string}
  schemas:
    Problem:
      type: object
      required: [type, title, status, detail]
      properties:
        type:
          type: string
          description: a relative URI; GET it for what it means
          enum:
            - /api/v1/problems/invalid-input
            - /api/v1/problems/malformed-request
            - /api/v1/problems/missing-token
            - /api/v1/problems/invalid-token
            - /api/v1/problems/forbidden-role
            - /api/v1/problems/out-of-scope
            - /api/v1/problems/not-found
            - /api/v1/problems/site-not-found
            - /api/v1/problems/mission-not-found
            - /api/v1/problems/zone-not-found
            - /api/v1/problems/model-not-found
            - /api/v1/problems/floor-image-not-found
            - /api/v1/problems/feed-not-found
            - /api/v1/problems/static-map-not-found
            - /api/v1/problems/layer-not-found
            - /api/v1/problems/method-not-allowed
            - /api/v1/problems/request-timeout
            - /api/v1/problems/conflict
            - /api/v1/problems/site-exists
            - /api/v1/problems/site-fixed
            - /api/v1/problems/mission-ended
            - /api/v1/problems/mission-other-site
            - /api/v1/problems/track-point-exists
            - /api/v1/problems/payload-too-large
            - /api/v1/problems/uri-too-long
            - /api/v1/problems/unsupported-media-type
            - /api/v1/problems/too-many-cells
            - /api/v1/problems/headers-too-large
            - /api/v1/problems/internal-error
            - /api/v1/problems/detector-unavailable
            - /api/v1/problems/storage-unavailable
            - /api/v1/problems/not-ready
            - /api/v1/problems/server-busy
            - /api/v1/problems/http-version-not-supported
        title: {type: string}
        status: {type: integer, minimum: 400, maximum: 599}
        detail: {type: string}
        instance: {type: string}
    ProblemType:
      type: object
      required: [type, status, title, description]
      properties:
        type: {type: string}
        status: {type: integer}
        title: {type: string}
        description: {type: string}
    Status:
      type: object
      required: [status]
      properties:
        status: {type: string, enum: [ok, ready]}
    Instant:
      oneOf:
        - {type: string, format: date-time}
        - {type: number, description: Unix seconds}
    Time:
      type: string
      format: date-time
      description: RFC 3339, UTC
    TimeOrNull:
      oneOf:
        - {$ref: "#/components/schemas/Time"}
        - {type: "null"}
    Point2:
      type: object
      required: [x, y]
      properties: {x: {type: number}, y: {type: number}}
    Point3:
      type: object
      required: [x, y, z]
      properties: {x: {type: number}, y: {type: number}, z: {type: number}}
    Site:
      type: object
      required: [id, timezone]
      properties:
        id: {type: string, pattern: "^[A-Za-z0-9._-]{1,64}$"}
        name: {type: string}
        timezone: {type: string, description: "IANA time zone, e.g. Europe/Rome"}
        cell_size: {type: number, default: 0.2, description: metres}
        slot_minutes: {type: integer, default: 60}
        slot_count: {type: integer, readOnly: true}
        data_version: {type: integer, readOnly: true}
        opening_hours:
          description: >
            When the site is open to the public, on its clocks: lines of a day or a run of days
            and windows, e.g. ["mon-sat 08:00-21:00", "sun 09:00-13:00"] (days no line names are
            closed). The presence models learn from the open
            hours; while the site is closed they expect only whom the robot saw while it was
            closed, or nobody. null while not known.
          type: [array, "null"]
          minItems: 1
          maxItems: 64
          items:
            type: string
            maxLength: 256
            pattern: "^(mon|tue|wed|thu|fri|sat|sun)(-(mon|tue|wed|thu|fri|sat|sun))? [0-9]{2}:[0-9]{2}-[0-9]{2}:[0-9]{2}(,[0-9]{2}:[0-9]{2}-[0-9]{2}:[0-9]{2})*$"
        floor_image_days:
          description: >
            Floor-camera images are dropped once processed unless the site opts in: then they
            are kept this many days after they were taken, for operators
            (/sites/{site}/floor-images). 0 (the default): none is kept. Lowering it deletes the
            images older than the new time at once.
          type: integer
          minimum: 0
          maximum: 3650
          default: 0
    SitePatch:
      type: object
      description: >
        A merge patch: name, opening_hours and floor_image_days change; the other fields of a
        site may be sent unchanged, but not changed (409 site-fixed); data_version is read-only
        and ignored, so what GET gave may be written back.
      properties:
        name: {type: string}
        opening_hours: {$ref: "#/components/schemas/Site/properties/opening_hours"}
        floor_image_days: {$ref: "#/components/schemas/Site/properties/floor_image_days"}
    FloorImage:
      type: object
      required: [id, mission, t, pose, color_bytes, depth_bytes, expires, color, depth]
      properties:
        id: {type: integer}
        mission: {type: string}
        t: {type: string, format: date-time, description: when the frame was taken}
        pose:
          type: object
          required: [x, y, yaw]
          properties:
            x: {type: number}
            y: {type: number}
            yaw: {type: number}
        color_bytes: {type: integer}
        depth_bytes: {type: integer}
        expires: {type: string, format: date-time, description: when retention deletes it}
        color: {type: string, description: path of its colour PNG}
        depth: {type: string, description: path of its depth PNG}
    FloorImageList:
      type: object
      required: [site, floor_image_days, images, next_after]
      properties:
        site: {type: string}
        floor_image_days: {type: integer}
        images: {type: array, items: {$ref: "#/components/schemas/FloorImage"}}
        next_after:
          type: [integer, "null"]
          description: pass as `after` for the next page; null on the last
    SiteList:
      type: object
      required: [sites]
      properties:
        sites: {type: array, items: {$ref: "#/components/schemas/Site"}}
    MissionRow:
      type: object
      required: [id, site, robot, start, end, ended]
      properties:
        id: {type: string}
        site: {type: string}
        robot: {type: string}
        start: {$ref: "#/components/schemas/TimeOrNull"}
        end: {$ref: "#/components/schemas/TimeOrNull"}
        ended: {type: boolean}
    Mission:
      description: a mission and how much it holds; `end` is null while the mission is open
      allOf:
        - {$ref: "#/components/schemas/MissionRow"}
        - type: object
          required: [poses, tracks, track_points, dirt_observations, floor_objects, detections]
          properties:
            poses: {type: integer}
            tracks: {type: integer}
            track_points: {type: integer}
            dirt_observations: {type: integer}
            floor_objects: {type: integer}
            detections: {type: integer}
    MissionList:
      type: object
      required: [missions]
      properties:
        missions: {type: array, items: {$ref: "#/components/schemas/MissionRow"}}
    NewMission:
      type: object
      properties:
        id: {type: string, description: optional; generated when absent}
        robot: {type: string}
        start: {$ref: "#/components/schemas/Instant"}
    MissionEnd:
      type: object
      properties:
        end: {$ref: "#/components/schemas/Instant"}
    Pose:
      type: object
      required: [t, x, y, yaw]
      properties:
        t: {$ref: "#/components/schemas/Instant"}
        x: {type: number}
        y: {type: number}
        yaw: {type: number, description: "radians, counter-clockwise from +x"}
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
    Accepted:
      type: object
      required: [mission, accepted]
      properties:
        mission: {type: string}
        accepted: {type: integer, description: how many items were committed}
    TracksAccepted:
      type: object
      required: [mission, accepted_tracks, accepted_points]
      properties:
        mission: {type: string}
        accepted_tracks: {type: integer}
        accepted_points: {type: integer}
    DetectionBatch:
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
    DetectionsAccepted:
      type: object
      required: [mission, detector, accepted]
      properties:
        mission: {type: string}
        detector: {type: string}
        accepted: {type: integer}
    Zone:
      type: object
      required: [name, polygon]
      properties:
        name: {type: string}
        polygon:
          type: array
          minItems: 3
          items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
    ZoneList:
      type: object
      required: [zones]
      properties:
        zones: {type: array, items: {$ref: "#/components/schemas/Zone"}}
    GridMetadata:
      type: object
      required: [site, layer, unit, frame, cell_size, origin, min_cell, width, height]
      properties:
        site: {type: string}
        layer: {type: string}
        unit: {type: string}
        frame: {const: map}
        cell_size: {type: number}
        origin: {$ref: "#/components/schemas/Point2"}
        min_cell:
          type: object
          required: [i, j]
          properties: {i: {type: integer}, j: {type: integer}}
        width: {type: integer, minimum: 0}
        height: {type: integer, minimum: 0}
        slot: {type: string}
        mission: {type: string}
        at: {$ref: "#/components/schemas/Time"}
        model: {type: string}
    LayerGrid:
      allOf:
        - {$ref: "#/components/schemas/GridMetadata"}
        - type: object
          required: [values]
          properties:
            rows: {type: string}
            values:
              type: array
              description: rows south to north, each west to east; null where unknown
              items: {type: array, items: {type: [number, "null"]}}
    HeatmapMetadata:
      allOf:
        - {$ref: "#/components/schemas/GridMetadata"}
        - type: object
          required: [scale, colormap, colormap_stops, range, value_min, value_max, known_cells]
          properties:
            scale: {type: integer}
            colormap: {type: string, enum: [viridis, ylorbr]}
            colormap_stops:
              type: array
              description: colours evenly along the map from value_min to value_max, for a legend
              items: {type: string, pattern: "^#[0-9a-f]{6}$"}
            range: {type: string, enum: [selection, week]}
            value_min: {type: number}
            value_max: {type: number}
            known_cells: {type: integer}
            rows: {type: string}
    ModelErrors:
      type: object
      required: [mae, rmse]
      description: >-
        Weighted errors in expected people. A zone's `model_scores` are cross-validated from sums
        of squares, which give no mean absolute error: `mae` is null there.
      properties: {mae: {type: [number, "null"]}, rmse: {type: number}}
    PresenceModel:
      type: string
      enum: [static, histogram, fremen]
    WhenToClean:
      type: object
      required: [site, zone, duration_s, from, to, model, model_scores, candidates]
      properties:
        site: {type: string}
        zone: {type: string}
        duration_s: {type: number}
        from: {$ref: "#/components/schemas/Time"}
        to: {$ref: "#/components/schemas/Time"}
        model: {$ref: "#/components/schemas/PresenceModel"}
        model_scores:
          type: object
          required: [train_samples, held_out_samples, static, histogram, fremen, fremen_order]
          properties:
            train_samples: {type: integer}
            held_out_samples: {type: integer}
            static: {$ref: "#/components/schemas/ModelErrors"}
            histogram: {$ref: "#/components/schemas/ModelErrors"}
            fremen: {$ref: "#/components/schemas/ModelErrors"}
            fremen_order: {type: integer}
        candidates:
          type: array
          items:
            type: object
            required: [start, end, slots, expected_people, confidence, has_data, model]
            properties:
              start: {$ref: "#/components/schemas/Time"}
              end: {$ref: "#/components/schemas/Time"}
              slots: {type: string, description: comma-separated slot labels the window spans}
              expected_people: {type: number}
              expected_person_seconds: {type: number}
              observed_fraction: {type: number}
              observed_seconds_per_cell: {type: number}
              assumed_seconds: {type: number, description: seconds of the window in slots never observed}
              pooled_seconds: {type: number, description: "of those, figured from the same hour on other days"}
              has_data: {type: boolean}
              confidence: {type: number, minimum: 0, maximum: 1}
              model: {$ref: "#/components/schemas/PresenceModel"}
    WhereToClean:
      type: object
      required: [site, at, duration_s, slots, zones]
      properties:
        site: {type: string}
        at: {$ref: "#/components/schemas/Time"}
        duration_s: {type: number}
        slots: {type: string}
        zones:
          type: array
          items:
            type: object
            required: [zone, score, dirty_fraction, expected_dirty_m2, expected_people, model, method, reason]
            properties:
              zone: {type: string}
              score: {type: number}
              dirty_fraction: {type: number}
              expected_dirty_m2: {type: number}
              expected_people: {type: number}
              observed_fraction: {type: number}
              dirt_known: {type: boolean}
              dirt_from_whole_week: {type: boolean}
              model: {$ref: "#/components/schemas/PresenceModel"}
              method: {type: string, enum: [wet, dry]}
              reason: {type: string}
    Schedule:
      type: object
      required: [site, date, duration_s, cleaning_time, windows, unscheduled]
      properties:
        site: {type: string}
        date: {type: string, format: date}
        duration_s: {type: number}
        cleaning_time:
          type: array
          items:
            type: object
            required: [start, end]
            properties:
              start: {$ref: "#/components/schemas/Time"}
              end: {$ref: "#/components/schemas/Time"}
        windows:
          type: array
          items:
            type: object
            required: [zone, start, end, expected_people, confidence, has_data, model]
            properties:
              zone: {type: string}
              start: {$ref: "#/components/schemas/Time"}
              end: {$ref: "#/components/schemas/Time"}
              expected_people: {type: number}
              confidence: {type: number}
              has_data: {type: boolean}
              model: {$ref: "#/components/schemas/PresenceModel"}
        unscheduled: {type: array, items: {type: string}, description: zones that found no window}
    Report:
      type: object
      description: >-
        What one mission did and found. Instants are UTC (start, end, first_seen); each has a twin
        in the site's local time with the UTC offset in force then (start_local,
        `2026-12-07T10:05:00+01:00`: RFC 3339 as well, the same instant), for readers who show
        them as they are.
      required: [mission, site, site_name, robot, timezone, start, end, start_local, end_local, duration_s, path_length_m, covered_m2, zones, dirt_spots, dirt_spots_total, dirt_area_m2, floor_objects, people, site_last_30_days]
      properties:
        mission: {type: string}
        site: {type: string, description: the site's id}
        site_name: {type: string}
        robot: {type: string}
        timezone: {type: string, description: "the site's IANA time zone, e.g. Europe/Rome"}
        start: {$ref: "#/components/schemas/TimeOrNull"}
        end: {$ref: "#/components/schemas/TimeOrNull"}
        start_local: {type: [string, "null"], format: date-time, description: start in the site's local time with its offset}
        end_local: {type: [string, "null"], format: date-time, description: end in the site's local time with its offset}
        duration_s: {type: number}
        path_length_m: {type: number}
        covered_m2: {type: number, description: floor the cleaning deck swept}
        zones:
          type: array
          items:
            type: object
            required: [zone, area_m2, covered_m2, missed_m2, covered_fraction]
            properties:
              zone: {type: string}
              area_m2: {type: number}
              covered_m2: {type: number}
              missed_m2: {type: number}
              covered_fraction: {type: number, minimum: 0, maximum: 1}
        dirt_spots:
          type: array
          description: the largest spots (20 at most), largest first; `number` is the one drawn on the report page's map
          items:
            type: object
            required: [number, x, y, area_m2, cells, zone]
            properties:
              number: {type: integer, minimum: 1}
              x: {type: number, description: "centroid, map frame, m"}
              y: {type: number}
              area_m2: {type: number}
              cells: {type: integer}
              zone: {type: [string, "null"], description: "the first zone (by name) holding the centroid; null: in none"}
        dirt_spots_total: {type: integer, description: "all spots, listed or not"}
        dirt_area_m2: {type: number, description: "of all spots"}
        floor_objects:
          type: array
          items:
            type: object
            required: [x, y, width_m, length_m, height_m, sightings, first_seen, first_seen_local]
            properties:
              x: {type: number}
              y: {type: number}
              width_m: {type: number}
              length_m: {type: number}
              height_m: {type: number}
              sightings: {type: integer}
              first_seen: {$ref: "#/components/schemas/Time"}
              first_seen_local: {type: string, format: date-time, description: first_seen in the site's local time with its offset}
        people:
          type: object
          required: [met, met_range_m, closest_approach_m]
          properties:
            met: {type: integer, description: tracks that came within met_range_m of the robot}
            met_range_m: {type: number}
            closest_approach_m: {type: [number, "null"], description: "null: nobody was met"}
        site_last_30_days:
          type: object
          required: [missions, covered_m2, dirt_spots, people_met]
          properties:
            missions: {type: integer}
            covered_m2: {type: number}
            dirt_spots: {type: integer}
            people_met: {type: integer}
    LidarCandidate:
      type: object
      required: [centroid, box, probability, person, points]
      properties:
        centroid: {$ref: "#/components/schemas/Point3"}
        box:
          type: object
          required: [min, max]
          properties:
            min: {$ref: "#/components/schemas/Point3"}
            max: {$ref: "#/components/schemas/Point3"}
        probability: {type: number}
        person: {type: boolean}
        points: {type: integer}
        features: {type: array, items: {type: number}}
    LidarDetections:
      type: object
      required: [frame, points, dropped_points, threshold, layout]
      properties:
        frame: {const: sensor}
        points: {type: integer}
        dropped_points: {type: integer}
        threshold: {type: number}
        layout: {type: string}
        detections: {type: array, items: {$ref: "#/components/schemas/LidarCandidate"}}
        candidates: {type: array, items: {$ref: "#/components/schemas/LidarCandidate"}}
    LidarFrame:
      type: object
      required: [mission, t, frame, points, detections]
      properties:
        mission: {type: string}
        t: {$ref: "#/components/schemas/Time"}
        frame: {const: map}
        points: {type: integer}
        detections:
          type: array
          items:
            type: object
            required: [x, y, z, probability]
            properties:
              x: {type: number}
              y: {type: number}
              z: {type: number}
              probability: {type: number}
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
          items: {type: [number, "null"]}
    ScanPeople:
      type: object
      required: [frame, beams, people]
      properties:
        mission: {type: string}
        t: {$ref: "#/components/schemas/Time"}
        frame: {type: string, enum: [laser, map]}
        beams: {type: integer}
        people:
          type: array
          items:
            type: object
            required: [x, y, legs, probability]
            properties:
              x: {type: number}
              y: {type: number}
              legs: {type: integer, minimum: 1, maximum: 2}
              probability: {type: number}
    RgbdUpload:
      type: object
      required: [depth]
      properties:
        depth: {type: string, contentMediaType: image/png, description: "16-bit single-channel PNG, millimetres"}
        color: {type: string, contentMediaType: image/png, description: "8-bit colour PNG, registered to depth; never stored"}
        metadata: {type: string, contentMediaType: application/json}
    MapDetection:
      type: object
      required: [x, y, z, probability]
      properties:
        x: {type: number}
        y: {type: number}
        z: {type: number}
        probability: {type: number, minimum: 0, maximum: 1}
    RgbdPoint:
      type: object
      required: [x, y, z]
      properties: {x: {type: number}, y: {type: number}, z: {type: number}}
    RgbdPeople:
      type: object
      required: [frame, floor, regions, upper_bodies, leg_candidates, leg_pairs]
      properties:
        frame: {type: string, enum: [camera_optical]}
        floor:
          oneOf:
            - type: "null"
            - type: object
              required: [frame, normal, camera_height_m]
              properties:
                frame: {type: string}
                normal: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
                camera_height_m: {type: number}
        regions: {type: integer, minimum: 0}
        upper_bodies:
          type: array
          items:
            type: object
            required: [box, score, position, height_m]
            properties:
              box:
                type: object
                required: [u, v, side]
                properties: {u: {type: integer}, v: {type: integer}, side: {type: integer}}
              score: {type: number}
              position: {$ref: "#/components/schemas/RgbdPoint"}
              height_m: {type: number}
        leg_candidates: {type: integer, minimum: 0}
        leg_pairs:
          type: array
          items:
            type: object
            required: [position, similarity, legs]
            properties:
              position: {$ref: "#/components/schemas/RgbdPoint"}
              similarity: {type: number}
              legs: {type: array, minItems: 2, maxItems: 2, items: {type: object}}
    FloorUpload:
      type: object
      required: [color, depth]
      properties:
        color: {type: string, contentMediaType: image/png, description: 8-bit colour PNG}
        depth: {type: string, contentMediaType: image/png, description: "16-bit single-channel PNG, millimetres"}
        ignore: {type: string, contentMediaType: image/png, description: mask of pixels to leave out}
        metadata: {type: string, contentMediaType: application/json}
    FloorResult:
      type: object
      required: [floor, objects, dirt]
      properties:
        mission: {type: string}
        t: {$ref: "#/components/schemas/Time"}
        floor:
          type: object
          required: [frame, normal, offset_m, inlier_fraction]
          properties:
            frame: {type: string}
            normal: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
            offset_m: {type: number}
            camera_height_m: {type: number}
            curvature: {type: array, items: {type: number}}
            inlier_fraction: {type: number}
            floor_pixel_fraction: {type: number}
        objects: {type: array, items: {type: object}}
        dirt:
          type: object
          required: [decided, blocks, dirty_blocks, dirty]
          properties:
            decided: {type: boolean}
            block_px: {type: integer}
            step_px: {type: integer}
            threshold: {type: number}
            blocks: {type: integer}
            dirty_blocks: {type: integer}
            dirty: {type: array, items: {type: object, required: [x, y, score]}}
    LiveTracks:
      type: object
      required: [mission, frame, ended, t, tracks]
      properties:
        mission: {type: string}
        frame: {const: map}
        ended: {type: boolean}
        t: {$ref: "#/components/schemas/TimeOrNull"}
        waiting_frames: {type: integer}
        late_frames: {type: integer}
        tracks:
          type: array
          items:
            type: object
            required: [id, x, y, vx, vy, position_std, covariance, last_update, updates]
            properties:
              id: {type: integer}
              x: {type: number}
              y: {type: number}
              vx: {type: number}
              vy: {type: number}
              position_std: {type: number}
              covariance:
                type: array
                minItems: 4
                maxItems: 4
                items: {type: array, minItems: 4, maxItems: 4, items: {type: number}}
              last_update: {$ref: "#/components/schemas/Time"}
              updates: {type: integer}
    LidarModels:
      type: object
      required: [kind, active_version, versions, online_learning]
      properties:
        kind: {type: string}
        active_version: {type: integer}
        versions:
          type: array
          items:
            type: object
            required: [version, active]
            properties:
              version: {type: integer}
              active: {type: boolean}
              source: {type: string}
              created: {$ref: "#/components/schemas/Time"}
        online_learning:
          type: object
          required: [enabled, rounds_done, training, rounds]
          properties:
            enabled: {type: boolean}
            rounds_done: {type: integer}
            max_rounds: {type: integer}
            round_positives: {type: integer}
            round_negatives: {type: integer}
            train_samples: {type: integer}
            holdout_samples: {type: integer}
            training: {type: boolean}
            last_error: {type: [string, "null"]}
            rounds: {type: array, items: {type: object}}
    CalendarFeed:
      type: object
      required: [name, site, created]
      properties:
        name: {type: string}
        site: {type: string}
        created: {$ref: "#/components/schemas/Time"}
        url:
          type: string
          description: >-
            only in the answer that made the feed: the address a calendar application subscribes
            to (relative to this server). It holds the feed's secret; it is shown once.
    CalendarFeedList:
      type: object
      required: [feeds]
      properties:
        feeds: {type: array, items: {$ref: "#/components/schemas/CalendarFeed"}}
    StaticMapMetadata:
      type: object
      required: [frame, cell_size, origin, width, height, occupied_cells, free_cells]
      properties:
        frame: {const: map}
        cell_size: {type: number}
        origin: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        width: {type: integer}
        height: {type: integer}
        occupied_cells: {type: integer}
        free_cells: {type: integer}
        png: {type: string}
  responses:
    BadRequest:
      description: a parameter or the body is malformed or out of range; `detail` says which
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Unauthorized:
      description: no bearer token, or one that is unknown or revoked
      headers:
        WWW-Authenticate: {$ref: "#/components/headers/WWW-Authenticate"}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Forbidden:
      description: the token's role may not do this, or it is scoped to other sites or another robot
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    NotFound:
      description: the site, mission, zone or model named does not exist
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Conflict:
      description: the request contradicts what is stored (the mission has ended, the site exists)
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    PayloadTooLarge:
      description: the body is larger than this route accepts
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    UnsupportedMediaType:
      description: the body's Content-Type is not one this route reads
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    UnprocessableContent:
      description: the request is well formed but asks for more than the server answers at once
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Unavailable:
      description: a detector's model or the database cannot serve; the client may retry later
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
paths:
  /healthz:
    get:
      operationId: getHealth
      tags: [service]
      summary: liveness
      security: []
      responses:
        "200":
          description: the process is serving
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Status"}
  /readyz:
    get:
      operationId: getReadiness
      tags: [service]
      summary: readiness (database open and writable, detectors loaded)
      security: []
      responses:
        "200":
          description: ready
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Status"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /metrics:
    get:
      operationId: getMetrics
      tags: [service]
      summary: Prometheus metrics (viewer or operator)
      description: >-
        Requests by route and status, a latency histogram, ingest counters, process figures and
        the build; text exposition format 0.0.4.
      responses:
        "200":
          description: text exposition format
          content:
            text/plain:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /api/v1/privacy:
    get:
      operationId: getPrivacy
      tags: [privacy]
      summary: what the server keeps of the people its robots see, and for how long (operator)
      description: >-
        As this server is configured: colour images of the forward camera are never stored,
        logged or answered; sensor frames are used in memory; people's detections and
        trajectories are kept per mission for `retention.raw_days` days after it ended (null:
        kept) and then deleted, while the aggregated layers stay; track ids are per mission;
        floor images are dropped unless a site opts in (floor_image_days), and
        floor_camera.sites_keeping_images lists the sites that do. docs/privacy.md says the same
        for a data-protection officer.
      responses:
        "200":
          description: the statement
          content:
            application/json:
              schema:
                type: object
                required: [forward_camera, floor_camera, detections_and_trajectories, aggregated_layers, access_log]
                properties:
                  forward_camera: {type: object}
                  floor_camera: {type: object}
                  lidar_and_laser: {type: object}
                  detections_and_trajectories:
                    type: object
                    required: [kept_days_after_mission_end]
                    properties:
                      kept_days_after_mission_end: {type: [number, "null"]}
                  aggregated_layers: {type: object}
                  access_log: {type: object}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /api/v1/openapi.yaml:
    get:
      operationId: getOpenApi
      tags: [service]
      summary: this document
      security: []
      responses:
        "200":
          description: OpenAPI 3.1
          content:
            application/yaml:
              schema: {type: string}
  /api/v1/problems/{type}:
    get:
      operationId: getProblemType
      tags: [service]
      summary: what a problem type means and what to do about it
      security: []
      parameters:
        - {name: type, in: path, required: true, schema: {type: string}}
      responses:
        "200":
          description: the problem type
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ProblemType"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites:
    get:
      operationId: listSites
      tags: [sites]
      summary: list the sites the token may see (viewer, operator, robot)
      responses:
        "200":
          description: sites
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SiteList"}
        "401": {$ref: "#/components/responses/Unauthorized"}
    post:
      operationId: createSite
      tags: [sites]
      summary: create a site (operator)
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/Site"}
      responses:
        "201":
          description: created; Location names it
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Site"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/sites/{site}:
    get:
      operationId: getSite
      tags: [sites]
      summary: one site, with its data version (it changes whenever a mission ends there)
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: the site
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Site"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
    patch:
      operationId: patchSite
      tags: [sites]
      summary: change a site's name or opening hours (operator); its data version moves on
      parameters: [{$ref: "#/components/parameters/site"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/SitePatch"}
      responses:
        "200":
          description: the site as stored now
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Site"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/sites/{site}/floor-images:
    get:
      operationId: listFloorImages
      tags: [privacy]
      summary: the floor-camera images the site keeps (operator), oldest first
      description: >-
        Only a site whose floor_image_days is above 0 keeps any: each for that many days after it
        was taken, as the robot sent it. Never cached.
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: mission, in: query, description: only this mission's, schema: {type: string}}
        - {name: after, in: query, description: "ids above this (next_after of the last page)", schema: {type: integer, minimum: 0}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 1000}}
      responses:
        "200":
          description: the images, without their pixels
          content:
            application/json:
              schema: {$ref: "#/components/schemas/FloorImageList"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/floor-images/{image}:
    delete:
      operationId: deleteFloorImage
      tags: [privacy]
      summary: delete one kept floor image now (operator)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/floorImage"}
      responses:
        "204": {description: deleted}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/floor-images/{image}/color.png:
    get:
      operationId: getFloorImageColor
      tags: [privacy]
      summary: a kept floor image's colour PNG, as the robot sent it (operator)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/floorImage"}
      responses:
        "200":
          description: the PNG; never cached
          content:
            image/png:
              schema: {type: string, contentMediaType: image/png}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/floor-images/{image}/depth.png:
    get:
      operationId: getFloorImageDepth
      tags: [privacy]
      summary: a kept floor image's depth PNG (16-bit millimetres), as the robot sent it (operator)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/floorImage"}
      responses:
        "200":
          description: the PNG; never cached
          content:
            image/png:
              schema: {type: string, contentMediaType: image/png}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/missions:
    get:
      operationId: listMissions
      tags: [sites]
      summary: the site's missions
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: missions, oldest first
          content:
            application/json:
              schema: {$ref: "#/components/schemas/MissionList"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
    post:
      operationId: startMission
      tags: [sites]
      summary: start a mission (robot); idempotent for a given id
      parameters: [{$ref: "#/components/parameters/site"}]
      requestBody:
        content:
          application/json:
            schema: {$ref: "#/components/schemas/NewMission"}
      responses:
        "201":
          description: created; Location names it
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
        "200":
          description: the mission existed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}:
    get:
      operationId: getMission
      tags: [sites]
      summary: a mission and what it holds
      parameters: [{$ref: "#/components/parameters/mission"}]
      responses:
        "200":
          description: the mission
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/missions/{mission}/poses:
    post:
      operationId: addPoses
      tags: [ingest]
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
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}/tracks:
    post:
      operationId: addTracks
      tags: [ingest]
      summary: add people trajectories in the map frame (robot); points merge by track and time
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {type: array, items: {$ref: "#/components/schemas/Track"}}
      responses:
        "200":
          description: committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/TracksAccepted"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}/dirt:
    post:
      operationId: addDirt
      tags: [ingest]
      summary: add dirt observations, one per cell per frame (robot)
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {type: array, items: {$ref: "#/components/schemas/DirtObservation"}}
      responses:
        "200":
          description: committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Accepted"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}/end:
    post:
      operationId: endMission
      tags: [ingest]
      summary: end the mission (robot); its data enters the slot layers
      description: >-
        The body is optional: without one (no Content-Length, or 0) the mission ends at its last
        data. Ending an ended mission again without an `end` (a retry) answers the same mission.
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        content:
          application/json:
            schema: {$ref: "#/components/schemas/MissionEnd"}
      responses:
        "200":
          description: ended
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Mission"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}/detections:
    post:
      operationId: addDetections
      tags: [ingest]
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
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/DetectionBatch"}
      responses:
        "200":
          description: the detections, committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/DetectionsAccepted"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}/tracks/live:
    get:
      operationId: getLiveTracks
      tags: [ingest]
      summary: the people the mission's tracker follows right now
      description: >-
        Each track's state in the map frame (x, y in m, vx, vy in m/s), its 4x4 covariance in the
        order x, vx, y, vy, the time of its last update and how many detections it has taken.
        `t` is the tracker's clock (the newest frame it applied); `waiting_frames` are in the
        reorder buffer. An ended mission has no live tracks.
      parameters: [{$ref: "#/components/parameters/mission"}]
      responses:
        "200":
          description: the live tracks
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LiveTracks"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/missions/{mission}/frames/lidar:
    post:
      operationId: addLidarFrame
      tags: [ingest]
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
            schema: {type: string, contentMediaType: application/octet-stream, description: "float32 x, y, z, intensity records, little-endian"}
          application/x-pcd:
            schema: {type: string, contentMediaType: application/x-pcd}
      responses:
        "200":
          description: the detections in the map frame, committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LidarFrame"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /api/v1/missions/{mission}/frames/floor:
    post:
      operationId: addFloorFrame
      tags: [ingest]
      summary: a floor RGB-D frame of the mission (robot); dirt per map cell and floor objects are stored
      description: >-
        As /perception/floor, with `metadata` required: `t` (RFC 3339 or Unix seconds) and `pose`
        {x, y, yaw}, the robot pose in the map frame. Floor pixels are projected through the floor
        surface into the site's cells; each cell seen gets one observation (dirty or clean) per
        frame, and when the mission ends the temporal median of those observations is its dirt
        layer. The pose, the observations and the floor objects are committed together.
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              allOf:
                - {$ref: "#/components/schemas/FloorUpload"}
                - {required: [metadata]}
      responses:
        "200":
          description: what the frame saw, committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/FloorResult"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/missions/{mission}/frames/scan2d:
    post:
      operationId: addLaserScan
      tags: [ingest]
      summary: a 2D laser scan of the mission (robot); people from legs become "legs" detections
      description: >-
        As /perception/scan2d, plus `t` (RFC 3339 or Unix seconds) and `pose` {x, y, yaw}, the
        robot pose in the map frame; the laser's mount in the robot frame is configured (`legs`
        section). The people are committed as detections of the "legs" detector with the laser's
        map pose (the tracker's polar model), the pose as a robot pose, and they feed the
        mission's live tracker.
      parameters: [{$ref: "#/components/parameters/mission"}]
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
                    t: {$ref: "#/components/schemas/Instant"}
                    pose:
                      type: object
                      required: [x, y, yaw]
                      properties: {x: {type: number}, y: {type: number}, yaw: {type: number}}
      responses:
        "200":
          description: people in the map frame, committed
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ScanPeople"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /api/v1/missions/{mission}/frames/rgbd:
    post:
      operationId: addRgbdFrame
      tags: [ingest]
      summary: a forward RGB-D camera frame of the mission (robot); upper bodies and leg pairs become detections
      description: >-
        As /perception/rgbd, with `metadata` required: `t` (RFC 3339 or Unix seconds) and `pose`
        {x, y, yaw}, the robot pose in the map frame; the camera's mount and intrinsics are
        configured (`rgbd` section; `metadata.intrinsics` overrides them). Upper bodies are
        committed as detections of the "upper_body" detector, leg pairs of "rgbd_legs", both with
        the camera's map pose (the tracker's polar model), and they feed the mission's live
        tracker. The colour image is used in memory for the legs' colour histograms and is never
        stored, logged or answered.
      parameters: [{$ref: "#/components/parameters/mission"}]
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              allOf:
                - {$ref: "#/components/schemas/RgbdUpload"}
                - {required: [metadata]}
      responses:
        "200":
          description: the people of the frame in the map frame, committed
          content:
            application/json:
              schema:
                type: object
                required: [mission, t, frame, upper_bodies, leg_pairs]
                properties:
                  mission: {type: string}
                  t: {$ref: "#/components/schemas/Time"}
                  frame: {type: string, enum: [map]}
                  upper_bodies: {type: array, items: {$ref: "#/components/schemas/MapDetection"}}
                  leg_pairs: {type: array, items: {$ref: "#/components/schemas/MapDetection"}}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /api/v1/sites/{site}/layers/{layer}:
    get:
      operationId: getLayer
      tags: [maps]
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
          description: the grid, its frame and what was selected
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LayerGrid"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "422": {$ref: "#/components/responses/UnprocessableContent"}
  /api/v1/sites/{site}/heatmaps/{layer}.png:
    get:
      operationId: getHeatmapPng
      tags: [maps]
      summary: a layer as a PNG (viridis, unknown transparent, +y up); metadata in X-Cleanmap-* headers
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/layer"}
        - {$ref: "#/components/parameters/slot"}
        - {$ref: "#/components/parameters/missionQuery"}
        - {$ref: "#/components/parameters/at"}
        - {$ref: "#/components/parameters/cellModel"}
        - {name: scale, in: query, description: pixels per cell (1-32), schema: {type: integer}}
        - {$ref: "#/components/parameters/colormap"}
        - {$ref: "#/components/parameters/range"}
        - {name: min, in: query, description: the value drawn as the colour map's first colour, schema: {type: number}}
        - {name: max, in: query, description: the value drawn as its last, schema: {type: number}}
        - {name: If-None-Match, in: header, schema: {type: string}}
      responses:
        "200":
          description: the image; ETag for revalidation
          content:
            image/png:
              schema: {type: string, contentMediaType: image/png}
        "304": {description: unchanged since the ETag}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/heatmaps/{layer}.json:
    get:
      operationId: getHeatmapMetadata
      tags: [maps]
      summary: the metadata of the same heatmap (origin, cell size, size, value range, colormap)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {$ref: "#/components/parameters/layer"}
        - {$ref: "#/components/parameters/slot"}
        - {$ref: "#/components/parameters/missionQuery"}
        - {$ref: "#/components/parameters/at"}
        - {$ref: "#/components/parameters/cellModel"}
        - {name: scale, in: query, description: pixels per cell (1-32), schema: {type: integer}}
        - {$ref: "#/components/parameters/colormap"}
        - {$ref: "#/components/parameters/range"}
        - {name: min, in: query, description: the value drawn as the colour map's first colour, schema: {type: number}}
        - {name: max, in: query, description: the value drawn as its last, schema: {type: number}}
      responses:
        "200":
          description: metadata
          content:
            application/json:
              schema: {$ref: "#/components/schemas/HeatmapMetadata"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/static-map.png:
    get:
      operationId: getStaticMapPng
      tags: [maps]
      summary: the site's static map (OctoMap projected to the site's cells), +y up
      description: >-
        Occupied cells black, free white, unknown transparent; one pixel per cell, the bottom-left
        pixel is the cell at the origin given by static-map.json. Built from the lidar frames of
        replayed missions.
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: PNG
          content:
            image/png:
              schema: {type: string, contentMediaType: image/png}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/static-map.json:
    get:
      operationId: getStaticMapMetadata
      tags: [maps]
      summary: the static map's frame, cell size, origin (m) and size
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: metadata
          content:
            application/json:
              schema: {$ref: "#/components/schemas/StaticMapMetadata"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/zones:
    get:
      operationId: listZones
      tags: [sites]
      summary: the site's zones
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: zones
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ZoneList"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
    post:
      operationId: putZone
      tags: [sites]
      summary: create or replace a zone (operator)
      parameters: [{$ref: "#/components/parameters/site"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/Zone"}
      responses:
        "201":
          description: created
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Zone"}
        "200":
          description: replaced
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Zone"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/sites/{site}/zones/{zone}:
    delete:
      operationId: deleteZone
      tags: [sites]
      summary: delete a zone (operator)
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: zone, in: path, required: true, schema: {type: string}}
      responses:
        "204": {description: deleted}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/when-to-clean:
    get:
      operationId: whenToClean
      tags: [planning]
      summary: candidate start times for cleaning a zone, fewest expected people first
      description: >-
        People are predicted by the zone's best presence model (`model`): the slot histogram,
        FreMEn or the static mean, whichever predicts the zone's samples best when each of four
        interleaved sets of days is predicted from the others (`model_scores`); the histogram
        unless another is clearly better.
        `confidence` shrinks where the zone was observed little.
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: zone, in: query, required: true, schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601, default PT1H", schema: {type: string}}
        - {name: from, in: query, description: "RFC 3339, default now", schema: {type: string}}
        - {name: to, in: query, description: "RFC 3339, default from + 24 h", schema: {type: string}}
        - {name: step, in: query, description: "ISO 8601, default PT15M", schema: {type: string}}
        - {name: limit, in: query, schema: {type: integer, default: 10, minimum: 1, maximum: 1000}}
      responses:
        "200":
          description: the candidates, fewest expected people first
          content:
            application/json:
              schema: {$ref: "#/components/schemas/WhenToClean"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/where-to-clean:
    get:
      operationId: whereToClean
      tags: [planning]
      summary: zones ranked by expected dirt and few expected people, each with its reason
      description: >-
        `method` is wet only where at most the site's `cleaning.wet_max_people` are expected;
        `model` is the presence model that predicted the people (histogram, fremen or static).
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: at, in: query, description: "RFC 3339, default now", schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601, default PT1H", schema: {type: string}}
      responses:
        "200":
          description: the zones, best first
          content:
            application/json:
              schema: {$ref: "#/components/schemas/WhereToClean"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/schedule:
    get:
      operationId: getSchedule
      tags: [planning]
      summary: a day's cleaning plan for one robot, a window per zone (JSON or iCalendar)
      description: >-
        Each zone gets one window of `duration` inside the site's cleaning hours and outside its
        excluded periods (config `cleaning`), where its presence model expects the fewest people;
        windows do not overlap; zones are placed by regret (the one that loses most if pushed off
        its best window first). `format=ics` or `Accept: text/calendar` answers RFC 5545
        iCalendar: one VEVENT per window (UTC times, stable UIDs per site, day and zone), one VTODO
        per zone no window was left for (X-CLEANMAP-UNSCHEDULED-ZONE), or one VTODO saying the
        site has no zones; SEQUENCE is the site's data version and LAST-MODIFIED the end of its
        latest mission, so a re-plan updates the same events. Zone names hold no commas, so
        `zones` is always a plain comma-separated list.
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: date, in: query, required: true, description: "the site's local day, YYYY-MM-DD", schema: {type: string, format: date}}
        - {name: zones, in: query, description: "comma-separated zone names; default every zone", schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601 per zone, default PT30M", schema: {type: string}}
        - {name: step, in: query, description: "ISO 8601, default PT15M", schema: {type: string}}
        - {name: format, in: query, schema: {type: string, enum: [json, ics]}}
      responses:
        "200":
          description: the windows and the zones that found none
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Schedule"}
            text/calendar:
              schema: {type: string}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/sites/{site}/calendar-feeds:
    get:
      operationId: listCalendarFeeds
      tags: [planning]
      summary: the site's calendar feeds (operator); their secrets are not shown again
      parameters: [{$ref: "#/components/parameters/site"}]
      responses:
        "200":
          description: feeds
          content:
            application/json:
              schema: {$ref: "#/components/schemas/CalendarFeedList"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
    post:
      operationId: createCalendarFeed
      tags: [planning]
      summary: make a calendar feed of the site's cleaning plan (operator)
      description: >-
        Calendar applications subscribe by URL and cannot send a bearer header, so a feed's
        address holds its own secret: a token good for this feed only. Give each subscriber its
        own feed, and revoke one that leaks.
      parameters: [{$ref: "#/components/parameters/site"}]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [name]
              properties:
                name: {type: string, description: "1-128 characters, no commas; shares the token names"}
      responses:
        "201":
          description: made; `url` is shown this once
          content:
            application/json:
              schema: {$ref: "#/components/schemas/CalendarFeed"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/sites/{site}/calendar-feeds/{name}:
    delete:
      operationId: revokeCalendarFeed
      tags: [planning]
      summary: revoke a calendar feed (operator); its address answers 404 from then on
      parameters:
        - {$ref: "#/components/parameters/site"}
        - {name: name, in: path, required: true, schema: {type: string}}
      responses:
        "204": {description: revoked}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/calendar-feeds/{token}/schedule.ics:
    get:
      operationId: getCalendarFeed
      tags: [planning]
      summary: a feed's calendar, for calendar applications (the address is the credential)
      description: >-
        The site's plans for `days` local days from today (default 7), as in the schedule's
        iCalendar form.
      security: []
      parameters:
        - {name: token, in: path, required: true, schema: {type: string}}
        - {name: days, in: query, schema: {type: integer, minimum: 1, maximum: 31, default: 7}}
        - {name: zones, in: query, description: "comma-separated zone names; default every zone", schema: {type: string}}
        - {name: duration, in: query, description: "ISO 8601 per zone, default PT30M", schema: {type: string}}
        - {name: step, in: query, description: "ISO 8601, default PT15M", schema: {type: string}}
      responses:
        "200":
          description: RFC 5545 iCalendar
          content:
            text/calendar:
              schema: {type: string}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/missions/{mission}/report.json:
    get:
      operationId: getReport
      tags: [reports]
      summary: what the mission did and found
      description: >-
        Duration, path length, the area the cleaning deck (0.7 m) swept and what each zone
        missed, dirt spots (dirty cells of the mission's median dirt layer within 0.2 m of each
        other are one spot: centroid, area, the zone it is in; the 20 largest, numbered by size
        as on the report page's map, and the total), floor objects met (sightings within 0.3 m
        merged), people met (tracks that came within 10 m of the robot) and the closest any
        came, and the site's figures over the 30 days up to the mission's end. Times are UTC,
        each beside the same instant in the site's local time with its offset (`start_local`).
      parameters: [{$ref: "#/components/parameters/mission"}]
      responses:
        "200":
          description: the report
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Report"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/missions/{mission}/report.html:
    get:
      operationId: getReportHtml
      tags: [reports]
      summary: the mission report as one self-contained page (images embedded, prints well)
      description: >-
        For a facilities manager, on screen or on paper: times in the site's local time with
        their UTC offset (`2026-12-07 10:05 +01:00`), a coverage map in metres (axes in the map
        frame, a scale bar, zone outlines, floor swept and not, walls) with the dirt spots
        numbered as in their table, the mission's people map with a numeric legend (person-seconds
        per cell), and tables that say "none" when empty. It prints on A4, or on Letter for a
        site whose time zone is in the US, Canada, Mexico, the Philippines or another country
        that uses Letter (`@page` size). No scripts.
      parameters: [{$ref: "#/components/parameters/mission"}]
      responses:
        "200":
          description: HTML with the coverage map, zones, dirt spots, floor objects, people and the site's 30 days
          content:
            text/html:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /api/v1/perception/lidar:
    post:
      operationId: detectLidar
      tags: [perception]
      summary: detect people in one lidar cloud (robot); stateless, nothing is stored
      description: >-
        The FLOBOT 3D-lidar detector: ground removal, ring clustering, human-size volume filter,
        71 features, the active SVM, probability threshold 0.7. Results are in the sensor frame.
      parameters:
        - {name: candidates, in: query, description: "true: every cluster that passed the volume filter, with features", schema: {type: boolean}}
      requestBody:
        required: true
        content:
          application/octet-stream:
            schema: {type: string, contentMediaType: application/octet-stream, description: "float32 x, y, z, intensity records, little-endian"}
          application/x-pcd:
            schema: {type: string, contentMediaType: application/x-pcd, description: "a PCD file (ascii, binary or binary_compressed)"}
      responses:
        "200":
          description: detections (or candidates) with centroid, box, probability, person, points
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LidarDetections"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /api/v1/perception/floor:
    post:
      operationId: detectFloor
      tags: [perception]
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
            schema: {$ref: "#/components/schemas/FloorUpload"}
      responses:
        "200":
          description: floor, objects and dirt of the frame
          content:
            application/json:
              schema: {$ref: "#/components/schemas/FloorResult"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /api/v1/perception/rgbd:
    post:
      operationId: detectRgbdPeople
      tags: [perception]
      summary: one forward RGB-D frame through the upper-body and leg detectors, answered in the camera frame (robot)
      description: >-
        multipart/form-data with `depth` (PNG, 16-bit single channel, millimetres), optional
        `color` (PNG, 8-bit, registered to depth, same size: the legs' colour histograms; without
        it legs pair by distance alone) and optional `metadata` (JSON; `intrinsics` {fx, fy, cx,
        cy} overrides the configured camera). Answers the floor, the upper bodies (box in depth
        pixels, template score, lower is better, and position) and the leg pairs (position,
        colour similarity, both legs), in the camera's optical frame (x right, y down, z forward).
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema: {$ref: "#/components/schemas/RgbdUpload"}
      responses:
        "200":
          description: the people of the frame
          content:
            application/json:
              schema: {$ref: "#/components/schemas/RgbdPeople"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /api/v1/perception/scan2d:
    post:
      operationId: detectLegs
      tags: [perception]
      summary: one 2D laser scan through the leg detector, answered in the laser frame (robot)
      description: >-
        Beam k points at angle_min + k * angle_increment, counter-clockwise from the laser's x
        axis; a null range is no return. Segments of the scan are classified as legs by a random
        forest; two legs closer than 0.6 m are one person at their midpoint, a lone confident leg
        is a person whose other leg is hidden.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/LaserScan"}
      responses:
        "200":
          description: people in the laser frame (m)
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ScanPeople"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /api/v1/models/lidar:
    get:
      operationId: listLidarModels
      tags: [perception]
      summary: the lidar person classifier versions, the active one, and online learning's state
      description: >-
        Version 0 is the model shipped in data/; higher versions were trained online and stored
        in the database with their held-back F1 and whether they were accepted.
      responses:
        "200":
          description: versions and learning status
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LidarModels"}
        "401": {$ref: "#/components/responses/Unauthorized"}
  /api/v1/models/lidar/active:
    post:
      operationId: activateLidarModel
      tags: [perception]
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
        "200":
          description: versions and learning status after the switch
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LidarModels"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "413": {$ref: "#/components/responses/PayloadTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "503": {$ref: "#/components/responses/Unavailable"}
