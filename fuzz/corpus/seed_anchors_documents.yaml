a: &x {b: 1}
c: *x
? [k]
: v
---
d: 2
