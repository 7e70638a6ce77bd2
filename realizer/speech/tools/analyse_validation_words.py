#!/usr/bin/python3
# Usage: analyse_validation_words.py WORDS.tsv (needs python3-numpy). Validation words only: never held out.
"""Error analysis of the validation network's clause-final words (train-timing --validate --words F),
and a k-fold ridge correction of their durations fitted on out-of-sample residuals. Validation only."""
import os, sys, collections
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np

from validation_words import load, phon, pclass, end_of, kind, share

rows, utts = load(sys.argv[1])

base, n = share(utts, lambda r: r['ours'])
print(f'validation words {n}, within 80 ms {base:.2f} %')
for r in rows:
    rs = utts[r['utterance']]
    nxt = rs[r['index'] + 1] if r['index'] + 1 < len(rs) else None
    r['kind'] = kind(r, nxt)
    r['ph'] = phon(r['phonemes'])
    r['next_ph'] = phon(nxt['phonemes']) if nxt else []
final = [r for r in rows if r['kind']]
for k in ('comma', 'semi', 'sent-end', 'dot-nonend', 'utt-last'):
    sel = lambda r, k=k: r['kind'] == k
    up, _ = share(utts, lambda r, k=k: r['actual'] if r['kind'] == k else r['ours'])
    e = np.array([r['ours'] - r['actual'] for r in final if r['kind'] == k])
    if len(e):
        print(f'{k:10s} n={len(e):5d} signed {e.mean()*1000:+6.1f} ms  abs {np.abs(e).mean()*1000:5.1f}  >20ms {np.mean(np.abs(e)>0.02)*100:4.1f} %  exact -> {up:.2f} %')
up, _ = share(utts, lambda r: r['actual'] if r['kind'] else r['ours'])
print(f'all clause-final exact -> {up:.2f} %')
plain = np.array([r['ours'] - r['actual'] for r in rows if not r['kind']])
print(f'plain n={len(plain)} signed {plain.mean()*1000:+.1f} abs {np.abs(plain).mean()*1000:.1f}')


def facts(r):
    ph = r['ph']
    vi = [i for i, p in enumerate(ph) if p[2]]
    lv = ph[vi[-1]] if vi else None
    after = len(ph) - vi[-1] - 1 if vi else len(ph)
    return {
        'kind': r['kind'], 'mark': end_of(r['word']) or '-',
        'vowels': str(min(len(vi), 4)),
        'stress': str(lv[1]) if lv else 'x',
        'long': str(int(bool(lv and (':' in lv[0] or (len(lv[0]) > 1 and (lv[0][1].isalpha() or lv[0][1] == '@') and lv[0][1] != '2'))))),
        'after': str(min(after, 3)),
        'last': pclass(ph[-1][0] if ph else None),
        'next': pclass(r['next_ph'][0][0] if r['next_ph'] else None),
        'sentence': 'first' if all(not x['sentence_end'] for x in utts[r['utterance']][:r['index']]) else 'later',
        'len': str(min(len(r['word'].strip(',.;:?!"\')(')), 10) // 3),
    }


for r in final:
    r['f'] = facts(r)
print('\nby fact (signed mean ours-actual, abs mean, n), clause-final words:')
for key in ('kind', 'mark', 'vowels', 'stress', 'long', 'after', 'last', 'next', 'sentence', 'len'):
    g = collections.defaultdict(list)
    for r in final:
        g[r['f'][key]].append(r['ours'] - r['actual'])
    print(' ', key + ':', '  '.join(f'{v}: {np.mean(e)*1000:+.1f}/{np.mean(np.abs(e))*1000:.1f} ({len(e)})' for v, e in sorted(g.items())))

# Ridge on the residual (actual - ours) of clause-final words; features one-hot facts, crossed with the
# kind of end; k-fold by utterance so that every correction is out of sample.
FULL = ('mark', 'vowels', 'stress', 'long', 'after', 'last', 'next', 'sentence', 'len')


def design(keys, crossed, with_ours):
    vocab = {}
    cols = []
    for r in final:
        f = r['f']
        names = ['bias', 'k=' + f['kind']] + [f'{k}={f[k]}' for k in keys]
        if crossed: names += [f"k={f['kind']}|{k}={f[k]}" for k in keys]
        cols.append([vocab.setdefault(nm, len(vocab)) for nm in names])
    D = len(vocab) + (1 if with_ours else 0)
    X = np.zeros((len(final), D))
    for i, (r, c) in enumerate(zip(final, cols)):
        X[i, c] = 1
        if with_ours: X[i, -1] = r['ours'] * 10
    return X


y = np.array([r['actual'] - r['ours'] for r in final])
uid = np.array([r['utterance'] for r in final])
folds = uid % 5
variants = [('bias per kind', (), False, False), ('facts', FULL, False, False), ('facts crossed with kind', FULL, True, False),
            ('facts crossed, ours as input', FULL, True, True)]
for name, keys, crossed, with_ours in variants:
    X = design(keys, crossed, with_ours)
    D = X.shape[1]
    for lam in (1, 10, 100, 1000):
        corr = np.zeros(len(final))
        for k in range(5):
            tr, te = folds != k, folds == k
            w = np.linalg.solve(X[tr].T @ X[tr] + lam * np.eye(D), X[tr].T @ y[tr])
            corr[te] = X[te] @ w
        for i, r in enumerate(final):
            r['corr'] = corr[i]
        s, _ = share(utts, lambda r: r['ours'] + r.get('corr', 0.0) if r['kind'] else r['ours'])
        print(f'{name:30s} ({D:3d} inputs) lambda {lam:5d}: within 80 ms {s:.2f} % (base {base:.2f}); '
              f'clause-final abs error {np.abs(y).mean()*1000:.1f} -> {np.abs(y - corr).mean()*1000:.1f} ms')

# Where the misses are: the onsets replayed with some words' durations exact, and how misses gather.
for r in rows:
    r['e'] = r['ours'] - r['actual']
    rs = utts[r['utterance']]
    r['final'] = r['sentence_end'] or r['index'] + 1 == r['words'] or any(c in ',;:.?!' for c in r['word'][-3:])
for lo in (20, 40, 60, 100):
    s, _ = share(utts, lambda r: r['actual'] if abs(r['e']) > lo / 1000 else r['ours'])
    s2, _ = share(utts, lambda r: r['actual'] if abs(r['e']) > lo / 1000 and r['final'] else r['ours'])
    s3, _ = share(utts, lambda r: r['actual'] if abs(r['e']) > lo / 1000 and not r['final'] else r['ours'])
    print(f'errors over {lo} ms exact: all {s:.2f} %, clause-final only {s2:.2f} %, plain only {s3:.2f} %')
s, _ = share(utts, lambda r: r['actual'] if r['final'] and 0.02 < abs(r['e']) <= 0.06 else r['ours'])
print(f'clause-final 20-60 ms errors exact: {s:.2f} % (base {base:.2f})')
# misses concentrated in few utterances?
miss = collections.Counter(); tot = collections.Counter()
for u, rs in utts.items():
    on = 0
    for r in rs:
        if r['index'] > 0 and r['counted']:
            tot[u] += 1; miss[u] += abs(on - r['actual_onset']) > 0.08
        on += r['ours']
m = sorted(miss.values(), reverse=True)
allm = sum(m)
print(f'missed words {allm} in {sum(1 for v in m if v)} of {len(utts)} utterances; the worst 10 % of utterances hold {sum(m[:len(m)//10])*100/allm:.0f} % of misses, worst 30 utterances {sum(m[:30])*100/allm:.0f} %')
# sign of cumulative drift at misses
pos = neg = 0
for u, rs in utts.items():
    on = 0
    for r in rs:
        if r['index'] > 0 and r['counted'] and abs(on - r['actual_onset']) > 0.08:
            pos += on > r['actual_onset']; neg += on < r['actual_onset']
        on += r['ours']
print(f'misses: ours late {pos}, ours early {neg}')
# correlation of consecutive clause-final errors in the same utterance
pairs = []
for u, rs in utts.items():
    fe = [r['e'] for r in rs if r['final'] and r['index'] + 1 < r['words']]
    pairs += list(zip(fe, fe[1:]))
a = np.array(pairs)
print(f'consecutive clause-final errors in one utterance: correlation {np.corrcoef(a[:,0], a[:,1])[0,1]:.3f} ({len(a)} pairs)')
fe = np.array([r['e'] for r in rows if r['final'] and r['index'] + 1 < r['words']])
print('clause-final (not utterance-last) |error| percentiles 50/75/90/95/99 ms:', np.round(np.percentile(np.abs(fe), [50, 75, 90, 95, 99]) * 1000, 1))
print(f'  over 20 ms: ours too long {np.mean(fe > 0.02)*100:.1f} %, too short {np.mean(fe < -0.02)*100:.1f} %')
# by actual duration quantile: regression to the mean?
act = np.array([r['actual'] for r in rows if r['final'] and r['index'] + 1 < r['words']])
q = np.quantile(act, [0.2, 0.4, 0.6, 0.8])
b = np.digitize(act, q)
print('  signed error by quintile of espeak duration:', [f'{fe[b==k].mean()*1000:+.1f}' for k in range(5)])
# within-sentence position of clause-final word errors
