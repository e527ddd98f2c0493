map: maps/house.yaml
robot: {name: tb3, start: [1.5, 2.0], radius: 0.2, speed: 0.5, unknown_is_free: true}
roadmap: {strategy: batch, nodes: 3000, k: 12, connect: knn, sampler: halton, seed: 4, cache: cache/house.taws, memory_budget_mib: 512}
plugins: {paths: [../my-plugins], call_limit: 30}
activities:
  - plugin: ring
    name: doughnuts
    pddl_action: inspect_doughnut
    options: {instances: [{name: d1, x: 1, y: 2}]}
preferences:
  - {plugin: zone, name: doors, options: {hard_regions: {file: prefs.yaml}}}
task:
  groups:
    - {name: order_0, activities: [d1], at_least: 1}
  precedence: [[d1, d1]]
  durations: {d1: 7}
sampler: {separation_radius: 0.3, suppression: 0.25, score_activities: all, enable_threshold: 0.5, seed: 9}
anytime: {initial_size: 2, step: 3, call_limit: 5, time_limit: 60, stop_when_optimal: false, max_calls: 4}
output: {json: out/run.json, svg: out/run.svg, plan: out/run.plan}
