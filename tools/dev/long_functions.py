#!/usr/bin/env python3
"""The longest functions in src/ (lines from the signature to the closing brace), longest
first: a review aid for the rule that no function runs past 80 lines. A function is a line
at column 0 that opens a brace after a parameter list (this code's clang-format style keeps
namespaces unindented), up to its matching close.

usage: tools/dev/long_functions.py [COUNT]   (default 20; run from the repository root)
"""
import re,sys,glob
res=[]
for f in glob.glob('src/**/*.cpp',recursive=True)+glob.glob('src/**/*.hpp',recursive=True):
    if '/glad/' in f: continue
    L=open(f).read().split('\n')
    i=0
    while i<len(L):
        line=L[i]
        # function start: a line at column 0 (or 2 inside namespace? we use col 0) ending with '{' that isn't namespace/struct/class/enum
        if re.match(r'^[A-Za-z].*\)\s*(const)?\s*(noexcept)?\s*(->.*)?\{\s*$', line) or (re.match(r'^[A-Za-z].*\{\s*$',line) and '(' in line and not re.match(r'^(namespace|struct|class|enum|union)',line)):
            depth=0; j=i
            while j<len(L):
                depth+=L[j].count('{')-L[j].count('}')
                if depth<=0 and j>i: break
                j+=1
            n=j-i+1
            name=line.strip()[:90]
            res.append((n,f,i+1,name))
            i=j+1
        else: i+=1
res.sort(reverse=True)
for r in res[:int(sys.argv[1]) if len(sys.argv)>1 else 20]: print(*r)
