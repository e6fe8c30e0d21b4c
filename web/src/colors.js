// One colour per generator (two shades: sub-generators k.1 and k.2) and per joint.
const GENERATOR = [['#4aa3ff', '#9ccfff'], ['#ff7a59', '#ffb8a3'], ['#5fd38d', '#a9ecc4'], ['#c792ea', '#e2c6f5'],
  ['#f2c94c', '#f8e3a0'], ['#56cfe1', '#a6e9f2']];
export const generatorColor = (index, sub = 0) => GENERATOR[(index - 1) % GENERATOR.length][sub];
export const JOINT_COLORS = ['#4aa3ff', '#ff7a59', '#5fd38d', '#c792ea', '#f2c94c', '#56cfe1', '#ff8fb1'];
