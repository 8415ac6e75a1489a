a: &a [x, x, x, x, x, x, x, x]
b: &b [*a, *a,  *b, *b, *b, a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b]
study: *c
