style: factory
seed: 7
resolution: 0.05
size_cells: [480, 320]
size_m: [24, 16]
origin: [0, 0, 0]
unknown_border: false
wall_thickness: 0.2
repairs: 0
building: [0, 0, 24, 16]
rooms:
  - {name: hall 1, rect: [0.2, 0.2, 9.540696, 15.8], centre: [4.870348, 8]}
  - {name: hall 2, rect: [9.740696, 0.2, 16.464361, 15.8], centre: [13.102528, 8]}
  - {name: hall 3, rect: [16.664361, 0.2, 23.8, 15.8], centre: [20.23218, 8]}
doors:
  - {name: door_1, x: 9.640696, y: 8.183748, width: 2, yaw: 1.57079632679}
  - {name: door_2, x: 16.564361, y: 7.151744, width: 2, yaw: 1.57079632679}
machines:
  - {name: C-BS, type: BS, x: 5.129219, y: 2.700306, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: -y}
  - {name: C-CS1, type: CS, x: 21.222368, y: 10.77844, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: C-CS2, type: CS, x: 14.494034, y: 3.021147, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: C-RS1, type: RS, x: 1.754035, y: 2.654748, yaw: 0, width: 0.7, depth: 0.35, input: +y}
  - {name: C-RS2, type: RS, x: 7.282453, y: 5.377917, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: C-DS, type: DS, x: 21.817239, y: 2.428501, yaw: 0, width: 0.7, depth: 0.35, input: +y}
  - {name: C-SS, type: SS, x: 21.498124, y: 4.89056, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: M-BS, type: BS, x: 2.553882, y: 8.163535, yaw: 0, width: 0.7, depth: 0.35, input: -y}
  - {name: M-CS1, type: CS, x: 4.712965, y: 11.205528, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: -y}
  - {name: M-CS2, type: CS, x: 5.216764, y: 5.153967, yaw: 0, width: 0.7, depth: 0.35, input: -y}
  - {name: M-RS1, type: RS, x: 11.612414, y: 2.399513, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: -y}
  - {name: M-RS2, type: RS, x: 18.818512, y: 10.828417, yaw: 0, width: 0.7, depth: 0.35, input: -y}
  - {name: M-DS, type: DS, x: 1.892483, y: 13.675607, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: M-SS, type: SS, x: 18.840983, y: 2.997436, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: BS-15, type: BS, x: 14.157478, y: 11.035728, yaw: 0, width: 0.7, depth: 0.35, input: +y}
  - {name: CS-16, type: CS, x: 2.503242, y: 5.255926, yaw: 0, width: 0.7, depth: 0.35, input: -y}
  - {name: CS-17, type: CS, x: 7.98447, y: 13.755208, yaw: 1.57079632679, width: 0.7, depth: 0.35, input: +y}
  - {name: RS-18, type: RS, x: 21.377312, y: 8.393095, yaw: 0, width: 0.7, depth: 0.35, input: -y}
first_aid:
  - {name: first_aid_1, x: 9.040696, y: 1.543886}
  - {name: first_aid_2, x: 10.240696, y: 12.521856}
  - {name: first_aid_3, x: 17.164361, y: 2.771101}
walls:
  - [0, 0, 24, 0.2]
  - [0, 15.8, 24, 16]
  - [0, 0, 0.2, 16]
  - [23.8, 0, 24, 16]
  - [9.540696, 0, 9.740696, 7.183748]
  - [9.540696, 9.183748, 9.740696, 16]
  - [16.464361, 0, 16.664361, 6.151744]
  - [16.464361, 8.151744, 16.664361, 16]
furniture:
  []
