import re,sys,glob
res=[]
for f in sorted(glob.glob('plugins/**/*.cpp',recursive=True)+glob.glob('engine/src/*.cpp')+glob.glob('plugins/**/*.hpp',recursive=True)+glob.glob('engine/src/*.hpp')):
    lines=open(f).read().split('\n')
    i=0
    while i<len(lines):
        l=lines[i]
        if l and (l[0].isalpha() or l[0]=='_') and not l.startswith(('namespace','struct','class','enum','using','template','typedef','extern','static const','const ','constexpr')) and not l.rstrip().endswith(';'):
            # find the line where the body opens
            k=i
            while k<len(lines) and '{' not in lines[k] and not lines[k].rstrip().endswith(';'): k+=1
            if k>=len(lines) or lines[k].rstrip().endswith(';'): i=k+1; continue
            depth=0; j=k
            while j<len(lines):
                depth+=lines[j].count('{')-lines[j].count('}')
                if depth<=0: break
                j+=1
            n=j-i+1
            if n>80: res.append((n,f,i+1,l.strip()[:70]))
            i=j+1
        else: i+=1
for r in sorted(res,reverse=True): print(*r)
print(len(res),'functions over 80 lines')
