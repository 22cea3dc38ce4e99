#!/usr/bin/python3
"""tests/fuzz/eqmod_seeds.py CORPUS-DIR - the seed corpus of fuzz_eqmod (called by make-corpus.sh).

An input of fuzz_eqmod is an eqmod script followed by the files it names, each after a line '%%% NAME'
(tests/fuzz/fuzz_eqmod.c). The seeds: every eqmod script of cases/ with its netlists (as shipped, and with
their surfaces and sensors renamed to the target's coordinates plunge, pitch, flap and load rows CG D3, CG V3,
CG A3, WR1 MX); the scripts and netlists of tests/shell/eqmod_*.sh and ths_*eqmod*.sh / ths_td_netnl.sh; the
netlist examples of docs/netlist.md and docs/eqmod.md's operations applied to the target's equations.
"""
import glob, os, re, sys

OPS = r'(?im)^\s*(CONTROL|SET|ADD|DERIVS?|SCALE|DYNPRES|ADDCOORD|BACKUP|RHS|AXES)\b'
# the shipped models' surfaces and sensors -> the target's
MAP = [('RUDDER', 'flap'), ('rudder', 'flap'), ('ELEV', 'pitch'), ('elevator', 'flap'), ('AILI', 'plunge'),
       ('AILO', 'flap'), ('"TIP A3"', '"CG A3"'), ('"GYRO V6"', '"CG V3"')]


def remap(text):
    for a, b in MAP:
        text = text.replace(a, b)
    return text


def named_files(script):
    """names given to CONTROL and DERIVS"""
    return re.findall(r'(?im)^\s*(?:CONTROL|DERIVS)\s+"?([^\s"#]+)', script)


def seed(script, files):
    out = script if script.endswith('\n') else script + '\n'
    for name in named_files(script):
        if name in files:
            body = files[name] if files[name].endswith('\n') else files[name] + '\n'
            out += '%%% ' + name + '\n' + body
    return out


def shell_strings(path):
    """(scripts, files) of a shell test: printf/run/expect strings with operations; heredoc and printf files"""
    text = open(path).read()
    files = {}
    for name, _, body in re.findall(r'cat >"\$T/([^"]+)" <<\'?(\w+)\'?\n(.*?)\n\2\n', text, re.S):
        files[name] = body + '\n'
    for body, name in re.findall(r"printf '([^']*)' >\"\$T/([^\"]+)\"", text):
        files[name] = body.replace('\\n', '\n')
    for name, body in re.findall(r"^expect (\w+) \d+ \"[^\"]*\" '[^']*' '([^']*)'", text, re.M):
        files[name + '.net'] = body.replace('\\n', '\n')
    scripts = []
    for s in re.findall(r"'([^']*)'", text):
        s = s.replace('\\n', '\n')
        lines = [l for l in s.splitlines() if l.strip() and not l.strip().startswith('#')]
        if lines and all(re.match(OPS, l) for l in lines):
            scripts.append(s)
    # ths_td_netnl.sh: mk NAME 'BODY' -> CONTROL NAME.net with "input column" + BODY + TAIL
    tail = re.search(r"^TAIL='([^']*)'", text, re.M)
    for name, body in re.findall(r"^mk (\w+) '([^']*)'", text, re.M):
        files[name + '.net'] = ('input column\n' + body + (tail.group(1) if tail else '')).replace('\\n', '\n')
        scripts.append('CONTROL %s.net\nRHS INPUT column\n' % name)
    return scripts, files


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    seeds = {}
    # cases: every script with its netlists, shipped and renamed
    for d in sorted(glob.glob('cases/*/')):
        files = {os.path.basename(f): open(f).read() for f in glob.glob(d + '*.net') + glob.glob(d + '*.txt')}
        for name, text in sorted(files.items()):
            if name.endswith('.txt') and re.search(OPS, text):
                case = os.path.basename(d.rstrip('/'))
                seeds['case_%s_%s' % (case, name)] = seed(text, files)
                seeds['case_%s_%s_mapped' % (case, name)] = remap(seed(text, files))
    # tests/shell
    for p in sorted(glob.glob('tests/shell/eqmod_*.sh') + glob.glob('tests/shell/ths_*eqmod*.sh') +
                    glob.glob('tests/shell/ths_td_netnl.sh')):
        scripts, files = shell_strings(p)
        base = os.path.basename(p)[:-3]
        for i, s in enumerate(scripts):
            seeds['%s_%02d' % (base, i)] = seed(s, files)
    # docs/netlist.md examples, closed on the target's equations
    text = open('docs/netlist.md').read()
    for i, block in enumerate(re.findall(r'^```\n(.*?)^```', text, re.M | re.S)):
        if re.search(r'(?m)^\s*drive\b', block):
            net = remap(block)
            rhs = 'RHS INPUT column\n' if re.search(r'(?m)^\s*input\s+column', net) else ''
            seeds['netlist_md_%d' % i] = 'CONTROL ex.net\n' + rhs + '%%% ex.net\n' + net
    # docs/eqmod.md: every operation on the target's equations, and the variants of the files
    ops = {
        'set': 'SET KHH 1 2 -7.25\nADD MHH flap plunge 0.5\n',
        'deriv': 'DERIV M4 pitch pitch 0.625 KFREQ=0.1\nDERIV C3 flap 1 0.2,0.1\nDERIVS d.txt\n'
                 '%%% d.txt\nM4 plunge flap 0.125\nM5 2 2 -0.75 KFREQ=0\nC3 2 "gust angle" 1.5,0\n',
        'scale': 'SCALE C3 2.5\nSCALE LM4 -1 KFREQ=0.1\nSCALE QHH 0.5,0.5\n',
        'dynpres': '# dynamic pressure 1250 -> 2000\nDYNPRES 2000\n',
        'addcoord': 'ADDCOORD "trim tab"\nSET KHH "trim tab" "trim tab" 10\nSET LM1 "WR1 MX" "trim tab" 3\n',
        'backup': 'BACKUP flap 1500\n',
        'rhs_surface': 'RHS SURFACE flap\n',
        'rhs_input': 'CONTROL col.net\nRHS INPUT column\n%%% col.net\ninput column\nsensor v "CG V3"\n'
                     'sum e +column -v\ngain g e 0.5\nlag act g 1 0.05\ndrive flap act replace\n',
        'axes': '# inertial to body axes\nAXES BODY\n',
        'axes_control': 'AXES BODY\nCONTROL n.net\n%%% n.net\nsensor a "CG A3"\nlag f a 0.01 0.2\n'
                        'actuator act f 0.02\ndrive flap act stiffness 5e4\n',
        'nonlinear': 'CONTROL nl.net\nRHS INPUT column\nADDCOORD extra\n%%% nl.net\ninput column\n'
                     'sensor h "CG D3"\nsum e +column -hk\ngain hk h 2\ngain g e 0.5\nlimit lim g -0.2 0.2\n'
                     'ratelimit r lim -2 2 1e-3\ntable t r -1 -1 0 0 1 2\nlag act t 1 0.05\n'
                     'drive flap act stiffness 2.0e4\n',
        'two_controls': 'CONTROL a.net\nCONTROL b.net\n%%% a.net\nsensor v "CG V3"\nlag act v 0.02 0.05\n'
                        'drive flap act replace\n%%% b.net\ninput stick\ngain g stick 1\nactuator p g 0.1\n'
                        'drive pitch p stiffness 300\n',
    }
    for name, s in ops.items():
        seeds['ops_' + name] = s
    for v in ('noloads', 'nobhh', 'sparse', 'noqs', 'noload1g'):
        seeds['variant_' + v] = '#fuzz: %s\nADDCOORD x\nSET KHH x x 1\nSCALE M4 2\nRHS SURFACE flap\nAXES BODY\n' % v
    seeds['variant_sparse_control'] = '#fuzz: sparse\n' + ops['rhs_input']
    for name, s in seeds.items():
        with open(os.path.join(out, re.sub(r'[^A-Za-z0-9_.-]', '_', name)), 'w') as f:
            f.write(s)
    print('fuzz_eqmod: %d seeds' % len(seeds))


main()
