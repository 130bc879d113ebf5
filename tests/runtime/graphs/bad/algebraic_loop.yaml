# expect: algebraic loop: a -> b -> a; every feedback loop needs a block without direct feedthrough
nodes:
  a: {plugin: test.gain, inputs: {in: /b}, outputs: {out: /a}}
  b: {plugin: test.gain, inputs: {in: /a}, outputs: {out: /b}}
