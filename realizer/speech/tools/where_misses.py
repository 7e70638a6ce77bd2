#!/usr/bin/python3
# Usage: where_misses.py WORDS.tsv (train-timing --validate --words F; python3-numpy). Validation words only:
# never run it on held-out words.
"""Where the whole-utterance misses (onsets more than 80 ms off) come from: each word's duration error by
class (the mark after it, the kind of word, its place in the utterance), what making a class's durations
exact would give, and which word's duration pushed each run of misses over the line (the culprit)."""
import os, sys, collections
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np

from validation_words import load, end_of, kind, share

rows, utts = load(sys.argv[1])
base, n = share(utts, lambda r: r['ours'])
print(f'validation words {n}, within 80 ms {base:.2f} %')


def word_kind(r, first):
    w = r['word']
    core = w.strip('.,;:?!"\'()[]-')
    if any(c.isdigit() for c in core): return 'number'
    if len(core) > 1 and core.isupper(): return 'all-caps'
    if '.' in core or (end_of(w) == '.' and len(core) <= 3 and core[:1].isupper()): return 'abbrev'
    if len(core) <= 1: return 'letter'
    if core[:1].isupper() and not first: return 'name'
    if any(c in w for c in '"()[]'): return 'quote'
    if '-' in core or "'" in core: return 'hyphen-apos'
    return 'word'


for u, rs in utts.items():
    sentence = 0
    first = True
    for k, r in enumerate(rs):
        nxt = rs[k + 1] if k + 1 < len(rs) else None
        r['kind'] = kind(r, nxt) or 'plain'
        r['mark'] = end_of(r['word']) or '-'
        r['wk'] = word_kind(r, first)
        r['sentence'] = min(sentence, 3)
        r['e'] = r['ours'] - r['actual']
        r['next_lower'] = bool(nxt and nxt['word'][:1].islower())
        first = bool(r['sentence_end'])
        sentence += r['sentence_end']

# Culprits: a run of misses starts where the onset error crosses 80 ms; the word before it made the step.
culprit = collections.Counter()
culprit_n = collections.Counter()
for u, rs in utts.items():
    onset, inside, who = 0.0, False, None
    for k, r in enumerate(rs):
        if k > 0 and r['counted']:
            miss = abs(onset - r['actual_onset']) > 0.080
            if miss and not inside:
                who = rs[k - 1]
                culprit_n[(who['kind'], who['mark'])] += 1
            if miss:
                culprit[(who['kind'], who['mark'])] += 1
            inside = miss
        onset += r['ours']
tot = sum(culprit.values())
print(f'\nmissed words {tot}; by the word whose duration started the run of misses (kind, mark): runs / missed words')
for key, v in culprit.most_common():
    print(f'  {key[0]:10s} {key[1]:4s} {culprit_n[key]:4d} runs {v:5d} words ({v * 100 / tot:4.1f} %)')


def table(title, key):
    print(f'\n{title}: n, signed mean, mean abs, share over 40 ms, sum of |error| over 40 ms, exact -> whole within 80 ms')
    g = collections.defaultdict(list)
    for r in rows:
        g[key(r)].append(r)
    for k, rs in sorted(g.items(), key=lambda kv: -sum(max(abs(r['e']) - 0.04, 0) for r in kv[1])):
        e = np.array([r['e'] for r in rs])
        ids = set(map(id, rs))
        up, _ = share(utts, lambda r: r['actual'] if id(r) in ids else r['ours'])
        big = np.abs(e) > 0.04
        print(f'  {str(k):28s} {len(e):6d} {e.mean() * 1000:+6.1f} {np.abs(e).mean() * 1000:5.1f} ms {big.mean() * 100:5.1f} % '
              f'{np.abs(e)[big].sum():6.2f} s  -> {up:.2f} % (+{up - base:.2f})')


notlast = [r for r in rows if r['index'] + 1 < r['words']]
table('by kind of clause end and mark', lambda r: (r['kind'], r['mark']))
table('by kind of word', lambda r: r['wk'])
table('clause-final words by kind of word', lambda r: (r['kind'] != 'plain', r['wk']))
table('by sentence in the utterance (0 first, 3 fourth or later)', lambda r: (r['kind'] != 'plain', r['sentence']))
table('full stops by what follows (lower case next: espeak makes no clause end)',
      lambda r: (r['mark'], r['kind'], 'lower' if r['next_lower'] else 'upper') if r['mark'] in '.?!' and r['mark'] != '-' else 'other')
print('\nthe 25 largest duration errors (validation only):')
for r in sorted(notlast, key=lambda r: -abs(r['e']))[:25]:
    rs = utts[r['utterance']]
    ctx = ' '.join(x['word'] for x in rs[max(0, r['index'] - 2):r['index'] + 3])
    print(f"  {r['e'] * 1000:+6.0f} ms  {r['kind']:10s} {r['wk']:8s} [{r['word']}]  ...{ctx}...")
