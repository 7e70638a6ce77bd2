# Reading `train-timing --validate --words F` (validation words only, never held out) for the analysis tools:
# the rows, their phonemes, the kind of clause end, and the whole-utterance share within 80 ms.
import collections


def load(path):
    rows = []
    with open(path) as f:
        head = f.readline().rstrip('\n').split('\t')
        for line in f:
            v = line.rstrip('\n').split('\t')
            if len(v) != len(head):
                continue
            r = dict(zip(head, v))
            for k in ('utterance', 'index', 'words', 'sentence_end', 'counted'):
                r[k] = int(r[k])
            for k in ('actual', 'ours', 'actual_onset', 'our_onset'):
                r[k] = float(r[k])
            rows.append(r)

    utts = collections.defaultdict(list)
    for r in rows:
        utts[r['utterance']].append(r)
    return rows, utts


VOWELS = set('aeiouAEIOUV03@')


def phon(s):
    out = []
    for w in s.replace('#', '').split(' '):
        for m in w.split('_'):
            st = 0
            while m and m[0] in "',%=":
                if m[0] == "'": st = 2
                elif m[0] == ',' and st == 0: st = 1
                m = m[1:]
            if m:
                out.append((m, st, m[0] in VOWELS))
    return out


def pclass(m):
    if m is None: return 'none'
    if m[0] in VOWELS: return 'vowel'
    if m in ('p', 't', 'k', 't#', 'tS'): return 'vl-stop'
    if m in ('b', 'd', 'g', 'dZ'): return 'vd-stop'
    if m in ('f', 's', 'S', 'T', 'h', 'x'): return 'vl-fric'
    if m in ('v', 'z', 'Z', 'D'): return 'vd-fric'
    if m in ('m', 'n', 'N', 'n-', 'm-'): return 'nasal'
    if m in ('l', 'r', 'l/', 'r-', 'w', 'j', 'l/2', '3:'): return 'liquid'
    return 'other'


def end_of(w):
    b = len(w)
    while b > 0 and not w[b - 1].isalnum(): b -= 1
    t = w[b:]
    for c in t:
        if c in ',;:.?!': return c if t.count('.') < 3 else '...'
    return ''


def kind(r, nxt):
    e = end_of(r['word'])
    if r['index'] + 1 == r['words']: return 'utt-last'
    if r['sentence_end']: return 'sent-end'
    if e in (',',): return 'comma'
    if e in (';', ':', '...'): return 'semi'
    if e in ('.', '?', '!'): return 'dot-nonend'
    return ''


def share(utts, dur_of):
    n = ok = 0
    for u, rs in utts.items():
        onset = 0.0
        for r in rs:
            if r['index'] > 0 and r['counted']:
                n += 1
                ok += abs(onset - r['actual_onset']) <= 0.080
            onset += dur_of(r)
    return 100.0 * ok / n, n
