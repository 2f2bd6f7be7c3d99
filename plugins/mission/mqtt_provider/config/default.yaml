mqtt_mission: {host: 127.0.0.1, port: 1883, client_id: onestack_mission, request_topic: onestack/mission/request,
               status_topic: onestack/mission/status, keepalive: 10, reconnect_min_s: 1, reconnect_max_s: 5, username: "",
               password_env: "", max_goals: 64, max_request_bytes: 65536, inbox: 16, warn_hold: 5}
