# taws scenario converted from the ROB-IS dataset
#   objects: simple_house_04doughnuts_variant01.yaml
#   problem: problem_1goal_simple_house_04doughnuts_variant01.yaml.pddl
#   preferences: prefs_test.yaml
map: "maps/simple_house.yaml"
robot:
  name: kenny
  start: [6.61, 5.41]
  radius: 0.0
  speed: 1.0
roadmap:
  strategy: expansion
  nodes: 2000
  min_separation: 0.35
  casting_distance: 0.7
  connect_radius: 1
  attempts: 200000
  seed: 1
activities:
  - plugin: ring
    name: doughnuts
    pddl_action: inspect_doughnut
    options:
      instances: {file: "object_config/simple_house_04doughnuts_variant01.yaml", key: doughnuts}
      activity_prefix: inspect
preferences:
  - plugin: zone
    name: "prefs_test"
    options:
      hard_regions: {file: "prefs/prefs_test.yaml", key: hard_prefs}
      soft_regions: {file: "prefs/prefs_test.yaml", key: soft_prefs}
task:
  groups:
    - name: "order_0"
      activities: ["dougnut_1"]
      at_least: 1
sampler:
  separation_radius: 0.0
  suppression: 0.0
  score_activities: task
  seed: 1
anytime:
  initial_size: 1
  step: 4
  call_limit: 10
  time_limit: 600
